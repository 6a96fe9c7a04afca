// Reads a label image with VTK, takes one label's boundary surface with FoldFree, and asks FoldFree whether it is what
// a topology-preserving warp must leave: closed, consistently oriented, how many components, no self-intersections.
#include "ffSurfaceChecks.h"
#include "ffSurfaceIO.h"
#include "ffVolumeSurface.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNIFTIImageReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include <iostream>
#include <string>

int
main(int argc, char * argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: " << argv[0] << " labels.nii[.gz] LABEL [surface.vtp]\n";
    return 2;
  }
  try
  {
    auto reader = vtkSmartPointer<vtkNIFTIImageReader>::New();
    reader->SetFileName(argv[1]);
    reader->Update();
    vtkImageData * image = reader->GetOutput();
    vtkDataArray * values = image->GetPointData()->GetScalars();
    if (!values || image->GetNumberOfPoints() == 0)
    {
      std::cerr << argv[1] << ": VTK read no voxels\n";
      return 1;
    }
    // VTK's image has no direction here (vtkNIFTIImageReader keeps the q/sform apart): the surface is in VTK's
    // index-aligned frame, which is all an inspection of its topology needs.
    foldfree::ScalarVolume volume;
    int * dimensions = image->GetDimensions();
    volume.Size = { dimensions[0], dimensions[1], dimensions[2] };
    volume.Origin = Eigen::Vector3d(image->GetOrigin());
    volume.Spacing = Eigen::Vector3d(image->GetSpacing());
    volume.Values.resize(values->GetNumberOfTuples());
    for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
    {
      volume.Values[i] = static_cast<float>(values->GetComponent(i, 0));
    }
    const foldfree::TriangleSurface surface = foldfree::ExtractLabelSurface(volume, std::stod(argv[2]));
    const foldfree::SurfaceCheckReport check = foldfree::CheckSurface(surface);
    std::cout << "label " << argv[2] << ": " << check.Triangles << " triangles, " << check.Components
              << " component(s), Euler characteristic " << check.EulerCharacteristic << ", closed "
              << (check.Closed ? "yes" : "no") << ", consistently oriented "
              << (check.ConsistentlyOriented ? "yes" : "no") << ", self-intersecting triangle pairs "
              << check.SelfIntersectingPairs << "\n";
    if (argc > 3)
    {
      foldfree::WriteSurface(argv[3], surface);
    }
    return check.Closed && check.ConsistentlyOriented ? 0 : 1;
  }
  catch (const std::exception & error)
  {
    std::cerr << error.what() << "\n";
    return 1;
  }
}
