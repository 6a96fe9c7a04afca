// The library form of `foldfree isosurface` and the overlay rasteriser of the planar commands' --png.
#include "ffIsosurfaceAnalysis.h"
#include "ffMeshOverlayPNG.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace
{
using namespace foldfree;

// A 32^3 volume (spacing 1, origin 0) holding `value(x, y, z)` at each voxel centre.
template <typename TFunction>
ScalarVolume
Volume(TFunction value)
{
  ScalarVolume volume;
  volume.Size = { 32, 32, 32 };
  for (int k = 0; k < 32; ++k)
  {
    for (int j = 0; j < 32; ++j)
    {
      for (int i = 0; i < 32; ++i)
      {
        volume.Values.push_back(float(value(double(i), double(j), double(k))));
      }
    }
  }
  return volume;
}

TEST(IsosurfaceAnalysis, ABallIsOneClosedSphereColouredByASecondVolume)
{
  const ScalarVolume ball =
    Volume([](double x, double y, double z) { return std::hypot(x - 15.5, y - 15.5, z - 15.5) < 10.0 ? 1.0 : 0.0; });
  const ScalarVolume height = Volume([](double, double, double z) { return 1.0 + z / 100.0; });
  IsosurfaceSettings settings;
  settings.Label = 1.0;
  const IsosurfaceAnalysis analysis = AnalyzeIsosurface(ball, height, "height", settings, "the ball");
  EXPECT_EQ(analysis.What, "label 1");
  EXPECT_EQ(analysis.Check.Components, 1);
  EXPECT_EQ(analysis.Check.EulerCharacteristic, 2);
  EXPECT_TRUE(analysis.Check.Closed);
  EXPECT_EQ(analysis.Check.SelfIntersectingPairs, 0);
  EXPECT_NEAR(analysis.EnclosedVolume, 4.0 / 3.0 * M_PI * 1000.0, 0.1 * 4.0 / 3.0 * M_PI * 1000.0);
  ASSERT_EQ(analysis.Scalars.size(), analysis.Surface.Vertices.rows());
  ASSERT_EQ(analysis.Surface.PointData.size(), 1u);
  EXPECT_EQ(analysis.Surface.PointData[0].Name, "height");
  // Trilinear sampling of a linear function is exact.
  const Eigen::VectorXd expected = (1.0 + analysis.Surface.Vertices.col(2).array() / 100.0).matrix();
  EXPECT_LT((analysis.Scalars - expected).cwiseAbs().maxCoeff(), 1e-5);
  const nlohmann::json json = analysis.ToJSON();
  EXPECT_EQ(json["components"], 1);
  EXPECT_EQ(json["label"], 1.0);
  EXPECT_TRUE(json["threshold"].is_null());
  EXPECT_NEAR(json["color_by"]["max"].get<double>(), analysis.Scalars.maxCoeff(), 1e-12);
  EXPECT_TRUE(SameVolumeGrid(ball, height));
  ScalarVolume shifted = height;
  shifted.Origin.x() = 0.5;
  EXPECT_FALSE(SameVolumeGrid(ball, shifted));

  settings.Label = 5.0;
  try
  {
    AnalyzeIsosurface(ball, ScalarVolume(), "", settings, "the ball");
    ADD_FAILURE() << "an absent label was accepted";
  }
  catch (const std::exception & error)
  {
    EXPECT_EQ(std::string(error.what()).rfind("the ball (label 5): ", 0), 0u) << error.what();
  }
}

TEST(MeshOverlay, DrawsPositiveTrianglesGreyAndFlippedOnesRed)
{
  PointMatrix<2> positions(4, 2);
  positions << 10, 10, 50, 10, 10, 50, 90, 90;
  CellMatrix<3> triangles(2, 3);
  // The first counter-clockwise (positive area), the second clockwise (flipped).
  triangles << 0, 1, 2, 1, 2, 3;
  OverlayView view;
  view.Width = 100;
  view.Height = 100;
  const std::vector<unsigned char> pixels = RasterizeMeshOverlay("picture.png", view, positions, triangles, {});
  ASSERT_EQ(pixels.size(), 100u * 100u * 3u);
  const auto at = [&pixels](int x, int y) { return &pixels[3 * std::size_t(y * 100 + x)]; };
  // (30, 10) lies on the edge 0-1 of the positive triangle only: grey.
  EXPECT_EQ(at(30, 10)[0], 140);
  EXPECT_EQ(at(30, 10)[1], 140);
  // The edge 2-3 of the flipped triangle passes (50, 70): red.
  EXPECT_EQ(at(50, 70)[0], 220);
  EXPECT_EQ(at(50, 70)[1], 0);
  // Far from every edge: the white background.
  EXPECT_EQ(at(95, 5)[0], 255);
  view.Width = 0;
  EXPECT_THROW(RasterizeMeshOverlay("picture.png", view, positions, triangles, {}), std::exception);

  const std::filesystem::path file = std::filesystem::temp_directory_path() / "ffMeshOverlayGTest.png";
  view.Width = 100;
  WriteMeshOverlayPNG(file.string(), "picture.png", view, positions, triangles, {});
  EXPECT_GT(std::filesystem::file_size(file), 100u);
  std::filesystem::remove(file);
}

} // namespace
