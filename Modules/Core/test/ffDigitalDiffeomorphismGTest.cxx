#include "ffDigitalDiffeomorphism.h"

#include <gtest/gtest.h>

namespace
{
foldfree::PointMatrix<3>
Grid(int n, double spacing)
{
  foldfree::PointMatrix<3> points(n * n * n, 3);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        points.row(i + n * (j + n * k)) << spacing * i, spacing * j, spacing * k;
      }
    }
  }
  return points;
}
} // namespace

TEST(DigitalDiffeomorphism, IdentityAndReflection)
{
  const int n = 6;
  foldfree::SampleGrid<3> grid;
  grid.Size = { n, n, n };
  foldfree::PointMatrix<3> points = Grid(n, 1.3);
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<3>(grid, points), 0);
  // A reflection of x folds every voxel; the same grid read with a left-handed direction does not.
  foldfree::PointMatrix<3> reflected = points;
  reflected.col(0) *= -1.0;
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<3>(grid, reflected), n * n * n);
  grid.OrientationSign = -1.0;
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<3>(grid, reflected), 0);
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<3>(grid, points), n * n * n);
}

TEST(DigitalDiffeomorphism, MovedVoxelFoldsAndTheLimiterShortensTheStep)
{
  const int n = 6;
  foldfree::SampleGrid<3> grid;
  grid.Size = { n, n, n };
  const foldfree::PointMatrix<3> points = Grid(n, 1.0);
  // Move the voxel (2, 2, 2) by 1.6 along x, past its neighbour at x = 3: at delta = 1 its forward x difference
  // and its neighbour's backward one are -0.6; below delta = 1 / 1.6 nothing crosses.
  foldfree::PointMatrix<3> displacement = foldfree::PointMatrix<3>::Zero(n * n * n, 3);
  displacement(2 + n * (2 + n * 2), 0) = 1.6;
  const foldfree::PointMatrixRef displacementRef(displacement);
  EXPECT_GE(foldfree::CountDigitallyFoldedVoxels<3>(grid, points, &displacementRef, 1.0), 2);
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<3>(grid, points, &displacementRef, 0.5), 0);
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<3>(grid, points, &displacementRef, 1.0, 1), 1);

  foldfree::DigitalDiffeomorphismStepStatistics statistics;
  const auto limiter = foldfree::DigitalDiffeomorphismStepLimiter<3>(grid, 1.0 / 64.0, &statistics);
  const double delta = limiter(1.0, points, displacement);
  EXPECT_DOUBLE_EQ(delta, 0.5);
  EXPECT_EQ(statistics.Halvings, 1u);
  EXPECT_EQ(statistics.UnconstrainedSteps, 0u);
  EXPECT_EQ(statistics.FoldedVoxels, 0);
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<3>(grid, points, &displacementRef, delta), 0);
}

TEST(DigitalDiffeomorphism, TwoDimensionalCornerStencils)
{
  const int n = 5;
  foldfree::SampleGrid<2> grid;
  grid.Size = { n, n };
  foldfree::PointMatrix<2> points(n * n, 2);
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      points.row(i + n * j) << i, j;
    }
  }
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<2>(grid, points), 0);
  // Push pixel (2, 2) past its +y neighbour: it and that neighbour fold.
  points(2 + n * 2, 1) = 3.5;
  EXPECT_EQ(foldfree::CountDigitallyFoldedVoxels<2>(grid, points), 2);
}
