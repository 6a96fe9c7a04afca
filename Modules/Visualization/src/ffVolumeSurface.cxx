#include "ffVolumeSurface.h"
#include "ffInputError.h"
#include "ffSurfaceValidation.h"
#include "ffVTKMessages.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>
#include <vector>

namespace foldfree
{

void
ValidateScalarVolume(const ScalarVolume & volume, const std::string & context)
{
  std::size_t voxels = 1;
  for (int d = 0; d < 3; ++d)
  {
    if (volume.Size[d] < 1)
    {
      throw InputError(context + ": the volume is empty (size " + std::to_string(volume.Size[0]) + " x " +
                       std::to_string(volume.Size[1]) + " x " + std::to_string(volume.Size[2]) + ")");
    }
    voxels *= static_cast<std::size_t>(volume.Size[d]);
  }
  if (voxels != volume.Values.size())
  {
    throw InputError(context + ": the volume has " + std::to_string(volume.Values.size()) + " values for " +
                     std::to_string(voxels) + " voxels");
  }
  if (!volume.Spacing.allFinite() || (volume.Spacing.array() <= 0.0).any())
  {
    throw InputError(context + ": the spacing must be positive and finite");
  }
  if (!volume.Origin.allFinite() || !volume.Direction.allFinite())
  {
    throw InputError(context + ": the origin and direction must be finite");
  }
  // Relative to the size of the columns, so that only a (nearly) singular direction matrix is refused.
  const double scale = volume.Direction.colwise().norm().prod();
  if (!(std::abs(volume.Direction.determinant()) > 1e-9 * scale))
  {
    throw InputError(context + ": the direction matrix is singular");
  }
}


namespace
{

using detail::VTKMessages;

std::string
Number(double value)
{
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

void
ValidateVolume(const ScalarVolume & volume, const std::string & context)
{
  ValidateScalarVolume(volume, context);
  const auto bad = std::find_if(volume.Values.begin(), volume.Values.end(), [](float v) { return !std::isfinite(v); });
  if (bad != volume.Values.end())
  {
    const auto index = static_cast<std::size_t>(bad - volume.Values.begin());
    const std::size_t nx = static_cast<std::size_t>(volume.Size[0]);
    const std::size_t ny = static_cast<std::size_t>(volume.Size[1]);
    throw InputError(context + ": the value at index (" + std::to_string(index % nx) + ", " +
                     std::to_string((index / nx) % ny) + ", " + std::to_string(index / (nx * ny)) + ") is NaN or Inf");
  }
}

/** The volume in index space (origin 0, spacing 1, identity direction) with one voxel of `padValue` around it: the
 * image's extent starts at -1, so a point VTK computes is directly a continuous index of `volume`. The physical
 * mapping is applied afterwards in double precision, because not every VTK 9.1 filter honours an image direction. */
template <typename TValue>
vtkSmartPointer<vtkImageData>
PaddedIndexImage(const ScalarVolume & volume, float padValue, TValue value)
{
  const int nx = volume.Size[0];
  const int ny = volume.Size[1];
  const int nz = volume.Size[2];
  const auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetExtent(-1, nx, -1, ny, -1, nz);
  const auto scalars = vtkSmartPointer<vtkFloatArray>::New();
  const vtkIdType px = nx + 2;
  const vtkIdType py = ny + 2;
  scalars->SetNumberOfTuples(px * py * (nz + 2));
  scalars->FillValue(padValue);
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      const std::size_t row =
        static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
      const vtkIdType paddedRow = 1 + px * ((j + 1) + py * (k + 1));
      for (int i = 0; i < nx; ++i)
      {
        scalars->SetValue(paddedRow + i, value(volume.Values[row + static_cast<std::size_t>(i)]));
      }
    }
  }
  image->GetPointData()->SetScalars(scalars);
  return image;
}

/** The contour of `image` at `isovalue` as a surface in `volume`'s physical space: exactly coincident points (a sample
 * equal to the isovalue puts several edge points on one grid point) merged, the triangles this collapses dropped, and
 * the orientation restored when the index-to-physical map is a reflection. */
TriangleSurface
ContourSurface(vtkImageData * image, double isovalue, const ScalarVolume & volume, const std::string & context)
{
  const auto flyingEdges = vtkSmartPointer<vtkFlyingEdges3D>::New();
  const auto messages = vtkSmartPointer<VTKMessages>::New();
  messages->Watch(flyingEdges);
  flyingEdges->SetInputData(image);
  flyingEdges->SetValue(0, isovalue);
  flyingEdges->ComputeNormalsOff();
  flyingEdges->ComputeGradientsOff();
  flyingEdges->ComputeScalarsOff();
  flyingEdges->InterpolateAttributesOff();
  flyingEdges->Update();
  if (messages->Failed())
  {
    throw InputError(context + ": VTK failed: " + messages->Summary());
  }
  vtkPolyData * contour = flyingEdges->GetOutput();

  const vtkIdType pointCount = contour->GetNumberOfPoints();
  std::vector<std::array<double, 3>> indexPoints(static_cast<std::size_t>(pointCount));
  for (vtkIdType p = 0; p < pointCount; ++p)
  {
    contour->GetPoint(p, indexPoints[static_cast<std::size_t>(p)].data());
  }
  std::vector<vtkIdType> order(indexPoints.size());
  std::iota(order.begin(), order.end(), vtkIdType{ 0 });
  std::sort(order.begin(),
            order.end(),
            [&](vtkIdType a, vtkIdType b)
            { return indexPoints[static_cast<std::size_t>(a)] < indexPoints[static_cast<std::size_t>(b)]; });
  std::vector<vtkIdType> representative(indexPoints.size());
  for (std::size_t r = 0; r < order.size(); ++r)
  {
    const auto p = static_cast<std::size_t>(order[r]);
    representative[p] = r > 0 && indexPoints[static_cast<std::size_t>(order[r - 1])] == indexPoints[p]
                          ? representative[static_cast<std::size_t>(order[r - 1])]
                          : static_cast<vtkIdType>(p);
  }

  std::vector<std::array<vtkIdType, 3>> triangles;
  triangles.reserve(static_cast<std::size_t>(contour->GetNumberOfPolys()));
  const auto iterator = vtk::TakeSmartPointer(contour->GetPolys()->NewIterator());
  for (iterator->GoToFirstCell(); !iterator->IsDoneWithTraversal(); iterator->GoToNextCell())
  {
    vtkIdType count = 0;
    const vtkIdType * ids = nullptr;
    iterator->GetCurrentCell(count, ids);
    if (count != 3)
    {
      throw InputError(context + ": flying edges produced a polygon with " + std::to_string(count) + " corners");
    }
    const std::array<vtkIdType, 3> triangle{ representative[static_cast<std::size_t>(ids[0])],
                                             representative[static_cast<std::size_t>(ids[1])],
                                             representative[static_cast<std::size_t>(ids[2])] };
    if (triangle[0] != triangle[1] && triangle[1] != triangle[2] && triangle[2] != triangle[0])
    {
      triangles.push_back(triangle);
    }
  }
  if (triangles.empty())
  {
    return {};
  }

  std::vector<int> newIndex(indexPoints.size(), -1);
  int vertexCount = 0;
  for (const auto & triangle : triangles)
  {
    for (vtkIdType p : triangle)
    {
      int & index = newIndex[static_cast<std::size_t>(p)];
      if (index < 0)
      {
        index = vertexCount++;
      }
    }
  }
  const Eigen::Matrix3d indexToPhysical = volume.Direction * volume.Spacing.asDiagonal();
  TriangleSurface surface;
  surface.Vertices.resize(vertexCount, 3);
  for (std::size_t p = 0; p < indexPoints.size(); ++p)
  {
    if (newIndex[p] >= 0)
    {
      const Eigen::Vector3d index(indexPoints[p][0], indexPoints[p][1], indexPoints[p][2]);
      surface.Vertices.row(newIndex[p]) = (volume.Origin + indexToPhysical * index).transpose();
    }
  }
  // VTK's flying edges orders the corners so that the normals point towards lower values in index space; a reflection
  // reverses that, and swapping two corners reverses it back.
  const bool reflection = indexToPhysical.determinant() < 0.0;
  surface.Triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    const auto row = static_cast<Eigen::Index>(t);
    surface.Triangles(row, 0) = newIndex[static_cast<std::size_t>(triangles[t][0])];
    surface.Triangles(row, 1) = newIndex[static_cast<std::size_t>(triangles[t][reflection ? 2 : 1])];
    surface.Triangles(row, 2) = newIndex[static_cast<std::size_t>(triangles[t][reflection ? 1 : 2])];
  }
  return surface;
}

} // namespace

TriangleSurface
ExtractIsosurface(const ScalarVolume & volume, double isovalue)
{
  const std::string context = "ExtractIsosurface";
  ValidateVolume(volume, context);
  if (!std::isfinite(isovalue))
  {
    throw InputError(context + ": the isovalue is not finite");
  }
  const auto [lowest, highest] = std::minmax_element(volume.Values.begin(), volume.Values.end());
  const auto image = PaddedIndexImage(volume, *lowest, [](float v) { return v; });
  TriangleSurface surface = ContourSurface(image, isovalue, volume, context);
  if (surface.Triangles.rows() == 0)
  {
    throw InputError(context + ": no surface at isovalue " + Number(isovalue) + ": the values lie in [" +
                     Number(*lowest) + ", " + Number(*highest) + "]");
  }
  return surface;
}

TriangleSurface
ExtractLabelSurface(const ScalarVolume & labels, double label)
{
  const std::string context = "ExtractLabelSurface";
  ValidateVolume(labels, context);
  if (!std::isfinite(label))
  {
    throw InputError(context + ": the label is not finite");
  }
  if (std::none_of(labels.Values.begin(), labels.Values.end(), [label](float v) { return v == label; }))
  {
    throw InputError(context + ": no voxel has the label " + Number(label));
  }
  // The indicator image of the label contoured at 1/2 puts each vertex at the middle of an edge that leaves the region,
  // where vtkDiscreteFlyingEdges3D would put it, but keeps one filter and one orientation rule for both functions and
  // gives the same closed surface whatever labels surround the region.
  const auto image = PaddedIndexImage(labels, 0.0f, [label](float v) { return v == label ? 1.0f : 0.0f; });
  TriangleSurface surface = ContourSurface(image, 0.5, labels, context);
  if (surface.Triangles.rows() == 0)
  {
    throw InputError(context + ": no surface for label " + Number(label));
  }
  return surface;
}

TriangleSurface
SmoothSurface(const TriangleSurface & surface, int iterations, double passBand)
{
  const std::string context = "SmoothSurface";
  detail::ValidateSurface(surface, context);
  if (iterations < 0)
  {
    throw InputError(context + ": the number of iterations must not be negative (" + std::to_string(iterations) + ")");
  }
  if (!(passBand > 0.0 && passBand < 2.0))
  {
    throw InputError(context + ": the pass band must lie in (0, 2), not " + Number(passBand));
  }
  if (iterations == 0 || surface.Triangles.rows() == 0)
  {
    return surface;
  }
  const auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(surface.Vertices.rows());
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    points->SetPoint(v, surface.Vertices(v, 0), surface.Vertices(v, 1), surface.Vertices(v, 2));
  }
  const auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->AllocateExact(surface.Triangles.rows(), 3 * surface.Triangles.rows());
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const vtkIdType ids[3] = { surface.Triangles(t, 0), surface.Triangles(t, 1), surface.Triangles(t, 2) };
    polys->InsertNextCell(3, ids);
  }
  const auto input = vtkSmartPointer<vtkPolyData>::New();
  input->SetPoints(points);
  input->SetPolys(polys);

  const auto smoother = vtkSmartPointer<vtkWindowedSincPolyDataFilter>::New();
  const auto messages = vtkSmartPointer<VTKMessages>::New();
  messages->Watch(smoother);
  smoother->SetInputData(input);
  smoother->SetNumberOfIterations(iterations);
  smoother->SetPassBand(passBand);
  // Coordinates scaled into the unit cube keep the Chebyshev filter stable whatever the unit.
  smoother->NormalizeCoordinatesOn();
  smoother->BoundarySmoothingOff();
  smoother->FeatureEdgeSmoothingOff();
  smoother->NonManifoldSmoothingOff();
  smoother->Update();
  if (messages->Failed())
  {
    throw InputError(context + ": VTK failed: " + messages->Summary());
  }
  vtkPolyData * output = smoother->GetOutput();
  if (output->GetNumberOfPoints() != surface.Vertices.rows())
  {
    throw InputError(context + ": VTK returned " + std::to_string(output->GetNumberOfPoints()) + " points for " +
                     std::to_string(surface.Vertices.rows()));
  }
  TriangleSurface smoothed = surface;
  for (Eigen::Index v = 0; v < smoothed.Vertices.rows(); ++v)
  {
    double point[3];
    output->GetPoint(v, point);
    smoothed.Vertices.row(v) << point[0], point[1], point[2];
  }
  return smoothed;
}

} // namespace foldfree
