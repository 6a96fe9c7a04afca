// WarpImageWithLandmarks: the library call behind `foldfree warp`, on a small synthetic volume.
#include "ffLandmarkImageWarp.h"

#include "ffTestImages.h"

#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

namespace
{
using ImageType = itk::Image<float, 3>;
using PointType = itk::Point<double, 3>;

PointType
Point(double x, double y, double z)
{
  PointType point;
  point[0] = x;
  point[1] = y;
  point[2] = z;
  return point;
}

ImageType::Pointer
RampVolume()
{
  // 16^3 voxels of 1.5 mm with Colin27's direction: LPS x and y from 12 down to -10.5, z from -12 up to 10.5.
  auto image = foldfree::testing::FlippedAxesImage<ImageType>(16, { 1.5, 1.5, 1.5 }, { 12.0, 12.0, -12.0 });
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(float(it.GetIndex()[0] + 2 * it.GetIndex()[1] + 3 * it.GetIndex()[2]));
  }
  return image;
}
} // namespace

TEST(LandmarkImageWarp, ReachesTheLandmarksWithoutFoldsAndReportsIt)
{
  const ImageType::Pointer moving = RampVolume();
  // One landmark moves 1.5 mm; four around it, not on one plane, stay.
  const std::vector<PointType> fixed{
    Point(0, 0, 0), Point(-6, -6, -6), Point(6, 6, -6), Point(6, -6, 6), Point(-6, 6, 6)
  };
  std::vector<PointType> target = fixed;
  target[0] = Point(1.5, 0, 0);
  foldfree::LandmarkImageWarpSettings settings;
  settings.Options.Tolerance = 0.0; // the filter's default: 1e-3 of the 1.5 mm spacing
  settings.InverseField = true;
  settings.Labels = { "a", "b", "c", "d", "e" };
  std::size_t observed = 0;
  double lastProgress = 0.0;
  const auto result = foldfree::WarpImageWithLandmarks<3>(
    moving.GetPointer(),
    nullptr,
    fixed,
    target,
    settings,
    [&observed](const foldfree::IterationRecord &) { ++observed; },
    [&lastProgress](double fraction) { lastProgress = fraction; });

  EXPECT_TRUE(result.Solve.Converged);
  EXPECT_DOUBLE_EQ(result.Solve.Tolerance, 1.5e-3);
  EXPECT_EQ(observed, result.Solve.Iterations.size());
  EXPECT_GT(observed, 0u);
  EXPECT_DOUBLE_EQ(lastProgress, 1.0);
  ASSERT_EQ(result.Constraints.Residuals.size(), 5u);
  for (double residual : result.Constraints.Residuals)
  {
    EXPECT_LT(residual, 1.5e-3);
  }
  // The written field, by central differences at every voxel: no fold, and it stretches somewhere.
  EXPECT_EQ(result.Quality.Elements, 16u * 16u * 16u);
  EXPECT_EQ(result.Quality.Folded, 0u);
  EXPECT_GT(result.Quality.MinimumDeterminant, 0.0);
  EXPECT_GT(result.Quality.MaximumDeterminant, 1.0);
  EXPECT_FALSE(result.WrittenFieldFolds());

  // The inverse field on the moving grid undoes the map: T(y + v(y)) = y at a voxel centre near the moved landmark.
  ASSERT_TRUE(result.InverseField);
  EXPECT_EQ(result.InverseFailures, 0);
  ImageType::IndexType index;
  moving->TransformPhysicalPointToIndex(Point(1.5, 0, 0), index);
  PointType y;
  moving->TransformIndexToPhysicalPoint(index, y);
  const PointType x = y + result.InverseField->GetPixel(index);
  EXPECT_LT(result.Filter->GetTransform()->TransformPoint(x).EuclideanDistanceTo(y), 1e-6);

  const nlohmann::json json = result.ToJSON();
  EXPECT_EQ(json.at("solve").at("unit").get<std::string>(), "mm");
  EXPECT_EQ(json.at("solve").at("iteration_count").get<std::size_t>(), observed);
  EXPECT_EQ(json.at("constraints").at("count").get<int>(), 5);
  EXPECT_EQ(json.at("constraints").at("labels")[2].get<std::string>(), "c");
  EXPECT_EQ(json.at("quality").at("element").get<std::string>(), "voxel");
  EXPECT_EQ(json.at("quality").at("folded").get<int>(), 0);
  EXPECT_EQ(json.at("inverse_failures").get<int>(), 0);
  EXPECT_EQ(json.at("digital_diffeomorphism").at("mode").get<std::string>(), "repair");
}
