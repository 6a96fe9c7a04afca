#include "ffPlanarImageWarp.h"

#include "ffInputError.h"
#include "ffShapeTriangulation.h"
#include "ffTriangleMeshBackwardMap.h"

#include "itkBSplineInterpolateImageFunction.h"
#include "itkContourExtractor2DImageFilter.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkNearestNeighborInterpolateImageFunction.h"
#include "itkWindowedSincInterpolateImageFunction.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace foldfree
{

PlanarInterpolation
ParsePlanarInterpolation(const std::string & text, const std::string & option)
{
  if (text == "nearest")
  {
    return PlanarInterpolation::Nearest;
  }
  if (text == "linear")
  {
    return PlanarInterpolation::Linear;
  }
  if (text == "bspline")
  {
    return PlanarInterpolation::BSpline;
  }
  if (text == "sinc")
  {
    return PlanarInterpolation::WindowedSinc;
  }
  throw InputError(option + " '" + text + "': use nearest, linear, bspline or sinc");
}

PlanarImage::Pointer
ResampleAtSources(const PlanarImage * input,
                  const PointMatrix<2> & sources,
                  const PlanarImage * like,
                  PlanarInterpolation interpolation,
                  double background)
{
  const auto size = like->GetLargestPossibleRegion().GetSize();
  const int width = int(size[0]);
  const int height = int(size[1]);
  if (sources.rows() != Eigen::Index(width) * height)
  {
    throw InputError("resampling: " + std::to_string(sources.rows()) + " source positions for " +
                     std::to_string(width) + " x " + std::to_string(height) + " pixels");
  }
  itk::InterpolateImageFunction<PlanarImage, double>::Pointer interpolator;
  switch (interpolation)
  {
    case PlanarInterpolation::Nearest:
      interpolator = itk::NearestNeighborInterpolateImageFunction<PlanarImage, double>::New();
      break;
    case PlanarInterpolation::Linear:
      interpolator = itk::LinearInterpolateImageFunction<PlanarImage, double>::New();
      break;
    case PlanarInterpolation::BSpline:
    {
      auto bspline = itk::BSplineInterpolateImageFunction<PlanarImage, double, double>::New();
      bspline->SetSplineOrder(3);
      interpolator = bspline;
      break;
    }
    case PlanarInterpolation::WindowedSinc:
      // Radius 4, ITK's default Hamming window and zero-flux boundary.
      interpolator = itk::WindowedSincInterpolateImageFunction<PlanarImage, 4>::New();
      break;
  }
  interpolator->SetInputImage(input);
  auto output = PlanarImage::New();
  output->CopyInformation(like);
  output->SetRegions(like->GetLargestPossibleRegion());
  output->Allocate();
  float * buffer = output->GetBufferPointer();
  const auto inputSize = input->GetLargestPossibleRegion().GetSize();
  const double xHigh = double(inputSize[0]) - 1.0;
  const double yHigh = double(inputSize[1]) - 1.0;
  tbb::parallel_for(0,
                    height,
                    [&](int row)
                    {
                      for (int column = 0; column < width; ++column)
                      {
                        const Eigen::Index p = Eigen::Index(row) * width + column;
                        const double x = sources(p, 0);
                        const double y = sources(p, 1);
                        double value = background;
                        // The mesh covers pixel centres 0 .. size - 1; a source a rounding error outside is clamped.
                        if (std::isfinite(x) && std::isfinite(y) && x >= -1e-6 && y >= -1e-6 && x <= xHigh + 1e-6 &&
                            y <= yHigh + 1e-6)
                        {
                          itk::ContinuousIndex<double, 2> index;
                          index[0] = std::clamp(x, 0.0, xHigh);
                          index[1] = std::clamp(y, 0.0, yHigh);
                          value = interpolator->EvaluateAtContinuousIndex(index);
                        }
                        buffer[p] = float(value);
                      }
                    });
  return output;
}

std::vector<PointMatrix<2>>
ShapeBoundaryPolygons(const PlanarImage * mask, double spacing, const std::string & context)
{
  const auto size = mask->GetLargestPossibleRegion().GetSize();
  auto padded = PlanarImage::New();
  PlanarImage::SizeType paddedSize;
  paddedSize[0] = size[0] + 2;
  paddedSize[1] = size[1] + 2;
  padded->SetRegions(paddedSize);
  padded->Allocate();
  padded->FillBuffer(0.0f);
  const float * from = mask->GetBufferPointer();
  float * to = padded->GetBufferPointer();
  for (std::size_t y = 0; y < size[1]; ++y)
  {
    for (std::size_t x = 0; x < size[0]; ++x)
    {
      to[(y + 1) * paddedSize[0] + x + 1] = from[y * size[0] + x] > 0.5f ? 1.0f : 0.0f;
    }
  }
  auto extractor = itk::ContourExtractor2DImageFilter<PlanarImage>::New();
  extractor->SetInput(padded);
  extractor->SetContourValue(0.5);
  extractor->VertexConnectHighPixelsOn();
  extractor->Update();
  std::vector<PointMatrix<2>> polygons;
  for (unsigned int n = 0; n < extractor->GetNumberOfIndexedOutputs(); ++n)
  {
    const auto * vertices = extractor->GetOutput(n)->GetVertexList();
    std::vector<Eigen::RowVector2d> points;
    double travelled = spacing;
    Eigen::RowVector2d previous(NAN, NAN);
    for (unsigned int k = 0; k < vertices->Size(); ++k)
    {
      const auto & vertex = vertices->ElementAt(k);
      // The pad shifts indices by one; the half-pixel contour outside the border pixels is clamped onto them.
      const Eigen::RowVector2d p(std::clamp(double(vertex[0]) - 1.0, 0.0, double(size[0]) - 1.0),
                                 std::clamp(double(vertex[1]) - 1.0, 0.0, double(size[1]) - 1.0));
      if (previous.allFinite())
      {
        travelled += (p - previous).norm();
      }
      previous = p;
      if (travelled >= spacing)
      {
        points.push_back(p);
        travelled = 0.0;
      }
    }
    // A closed contour repeats its first point at the end.
    while (points.size() > 1 && (points.back() - points.front()).norm() < 0.5 * spacing)
    {
      points.pop_back();
    }
    if (points.size() >= 3)
    {
      PointMatrix<2> polygon(Eigen::Index(points.size()), 2);
      for (std::size_t k = 0; k < points.size(); ++k)
      {
        polygon.row(Eigen::Index(k)) = points[k];
      }
      polygons.push_back(polygon);
    }
  }
  if (polygons.empty())
  {
    throw InputError(context + ": the mask has no shape (no pixel above 0.5, or only specks)");
  }
  return polygons;
}

PlanarMesh
TriangulatePlanarImage(const PlanarImage * image, bool shape, double step, const std::string & context)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  const double width = double(size[0]) - 1.0;
  const double height = double(size[1]) - 1.0;
  if (width < 1.0 || height < 1.0)
  {
    throw InputError(context + ": the image needs at least 2 x 2 pixels");
  }
  if (!shape)
  {
    return TriangulateRectangle(width, height, step);
  }
  // The outline is sampled finer than the triangles (at most 4 pixels apart) so thin parts keep their shape.
  return TriangulatePolygons(ShapeBoundaryPolygons(image, std::clamp(0.5 * step, 1.0, 4.0), context), step, context);
}

PlanarImage::Pointer
WarpPlanarImage(const PlanarImage * image,
                const ShapeDeformationResult & deformation,
                PlanarInterpolation interpolation,
                double background)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  const PointMatrix<2> sources = BackwardMapPixels(
    deformation.RestVertices, deformation.Positions, deformation.Triangles, int(size[0]), int(size[1]));
  return ResampleAtSources(image, sources, image, interpolation, background);
}

std::vector<unsigned char>
GreyBytes(const PlanarImage * image)
{
  const std::size_t count = image->GetLargestPossibleRegion().GetNumberOfPixels();
  const float * buffer = image->GetBufferPointer();
  float low = INFINITY, high = -INFINITY;
  for (std::size_t p = 0; p < count; ++p)
  {
    if (std::isfinite(buffer[p]))
    {
      low = std::min(low, buffer[p]);
      high = std::max(high, buffer[p]);
    }
  }
  std::vector<unsigned char> grey(count, 0);
  const double range = high > low ? double(high - low) : 1.0;
  for (std::size_t p = 0; p < count; ++p)
  {
    grey[p] = std::isfinite(buffer[p]) ? (unsigned char)std::lround(255.0 * (double(buffer[p]) - low) / range) : 0;
  }
  return grey;
}

} // namespace foldfree
