// The library form of `foldfree demo`: the bundled 2-D swap, deformed on a grid, measured at the grid points.
#include "ffLandmarkGridDemo.h"

#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

namespace
{
using namespace foldfree;

TEST(LandmarkGridDemo, TheSwapConvergesWithoutFoldingWhereTheOneShotSplineFolds)
{
  const LandmarkPairTable table = ReadLandmarkPairTable(foldfree::testing::DataPath("Landmarks/demo-swap-2d.csv"));
  ASSERT_EQ(table.Dimension, 2u);
  LandmarkGridDemoSettings settings;
  settings.GridSize = 31;
  const LandmarkGridGeometry grid = LandmarkGridAround(table, settings);
  EXPECT_EQ(grid.Samples, 31 * 31);
  const LandmarkGridDemoResult result = DeformLandmarkGrid(table, settings);
  EXPECT_EQ(result.Grid.Samples, grid.Samples);
  EXPECT_DOUBLE_EQ(result.Grid.Spacing, grid.Spacing);
  EXPECT_TRUE(result.Solve.Converged) << result.Solve.StopReason;
  EXPECT_DOUBLE_EQ(result.Solve.Tolerance, 1e-3 * grid.Spacing) << "DESIGN.md's default tolerance";
  ASSERT_EQ(result.Constraints.Residuals.size(), std::size_t(table.Fixed.rows()));
  for (double residual : result.Constraints.Residuals)
  {
    EXPECT_LT(residual, result.Solve.Tolerance);
  }
  EXPECT_EQ(result.Quality.Element, "grid_point");
  EXPECT_EQ(result.Quality.Elements, std::size_t(grid.Samples));
  EXPECT_EQ(result.Quality.Folded, 0u);
  EXPECT_GT(result.Quality.MinimumDeterminant, 0.0);
  ASSERT_TRUE(result.OneShot);
  EXPECT_GT(result.OneShot->Folded, 0u);
  const nlohmann::json json = result.ToJSON();
  EXPECT_EQ(json["dimension"], 2);
  EXPECT_EQ(json["baselines"]["one_shot"]["folded"], result.OneShot->Folded);

  settings.CompareOneShot = false;
  settings.GridSize = 5;
  EXPECT_FALSE(DeformLandmarkGrid(table, settings).ToJSON().contains("baselines"));
}

} // namespace
