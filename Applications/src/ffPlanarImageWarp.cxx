#include "ffPlanarImageWarp.h"

#include "ffInputError.h"

#include "itkBSplineInterpolateImageFunction.h"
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
