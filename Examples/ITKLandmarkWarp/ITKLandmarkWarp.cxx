// Warps a 3-D image so that the fixed landmarks land on the moving ones, foldover-free, in an ITK pipeline.
#include "ffLandmarkFileIO.h"
#include "itkFoldoverFreeLandmarkWarpImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkNearestNeighborInterpolateImageFunction.h"

#include <iostream>
#include <string>

int
main(int argc, char * argv[])
{
  if (argc < 5)
  {
    std::cerr << "usage: " << argv[0] << " moving-image fixed.fcsv moving.fcsv output-image [nearest]\n";
    return 2;
  }
  using ImageType = itk::Image<float, 3>;
  using FilterType = itk::FoldoverFreeLandmarkWarpImageFilter<ImageType, ImageType>;
  try
  {
    // Slicer's .fcsv holds RAS points; the reader returns ITK's LPS.
    const foldfree::LandmarkPairs pairs = foldfree::ReadLandmarkPairs(argv[2], argv[3]);
    FilterType::LandmarkContainer fixed(pairs.Fixed.rows()), moving(pairs.Moving.rows());
    for (Eigen::Index i = 0; i < pairs.Fixed.rows(); ++i)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        fixed[i][d] = pairs.Fixed(i, d);
        moving[i][d] = pairs.Moving(i, d);
      }
    }
    const ImageType::Pointer image = itk::ReadImage<ImageType>(argv[1]);
    auto warp = FilterType::New();
    warp->SetMovingImage(image);
    warp->SetReferenceImage(image);
    warp->SetUseReferenceImage(true);
    warp->SetFixedLandmarks(fixed);
    warp->SetMovingLandmarks(moving);
    if (argc > 5 && std::string(argv[5]) == "nearest") // label maps keep their labels
    {
      warp->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<ImageType, double>::New());
    }
    itk::WriteImage(warp->GetOutput(), argv[4], true);
    std::cout << "converged " << warp->GetConverged() << ", landmark residual " << warp->GetResidual()
              << " mm, folded voxels " << warp->GetFoldedVoxels() << ", min det J "
              << warp->GetMinimumJacobianDeterminant() << "\n";
    return warp->GetConverged() && warp->GetFoldedVoxels() == 0 ? 0 : 1;
  }
  catch (const std::exception & error)
  {
    std::cerr << error.what() << "\n";
    return 1;
  }
}
