// Resampling of matched ROI patches, thesis Sec. 6.4.3 (first half): the unit-square embedding of a disk-like patch
// (planar grids map affinely, curved patches without flips, corners pinned), point location against a brute-force
// search, barycentric resampling of a height field to the linear interpolation error, and bad input.
#include "ffPatchResampling.h"

#include "ffInputErrorMessage.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

namespace
{
using namespace foldfree;
using foldfree::testing::Contains;
using foldfree::testing::InputErrorMessage;

struct Grid
{
  PointMatrix<3> Vertices;
  TriangleMatrix Triangles;
  std::array<int, 4> Corners{};
};

/** An nx-by-ny vertex grid at (xs[i], ys[j], height(x, y)), each cell split along a random diagonal, triangles
 * counter-clockwise seen from +z; corners counter-clockwise from (xs[0], ys[0]). */
Grid
MakeGrid(const std::vector<double> & xs,
         const std::vector<double> & ys,
         const std::function<double(double, double)> & height,
         unsigned seed)
{
  const int nx = int(xs.size());
  const int ny = int(ys.size());
  Grid grid;
  grid.Vertices.resize(nx * ny, 3);
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      grid.Vertices.row(j * nx + i) << xs[std::size_t(i)], ys[std::size_t(j)],
        height(xs[std::size_t(i)], ys[std::size_t(j)]);
    }
  }
  std::mt19937 random(seed);
  grid.Triangles.resize(2 * (nx - 1) * (ny - 1), 3);
  int t = 0;
  for (int j = 0; j + 1 < ny; ++j)
  {
    for (int i = 0; i + 1 < nx; ++i)
    {
      const int a = j * nx + i;
      const int b = a + 1;
      const int c = a + nx + 1;
      const int d = a + nx;
      if (random() % 2 == 0)
      {
        grid.Triangles.row(t++) << a, b, c;
        grid.Triangles.row(t++) << a, c, d;
      }
      else
      {
        grid.Triangles.row(t++) << a, b, d;
        grid.Triangles.row(t++) << b, c, d;
      }
    }
  }
  grid.Corners = { 0, nx - 1, nx * ny - 1, (ny - 1) * nx };
  return grid;
}

std::vector<double>
Uniform(int n, double length)
{
  std::vector<double> values(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    values[std::size_t(i)] = length * i / (n - 1);
  }
  return values;
}

double
DoubleArea(const PointMatrix<2> & uv, const TriangleMatrix & triangles, Eigen::Index t)
{
  const Eigen::RowVector2d e1 = uv.row(triangles(t, 1)) - uv.row(triangles(t, 0));
  const Eigen::RowVector2d e2 = uv.row(triangles(t, 2)) - uv.row(triangles(t, 0));
  return e1.x() * e2.y() - e1.y() * e2.x();
}

double
Bumps(double x, double y)
{
  return 0.25 * std::sin(6.0 * x) * std::cos(5.0 * y) + 0.15 * std::exp(-20.0 * ((x - 0.4) * (x - 0.4) + y * y));
}

Eigen::Vector3d
UnclampedBarycentric(const PointMatrix<2> & uv, const TriangleMatrix & triangles, int t, const Eigen::Vector2d & q)
{
  const Eigen::Vector2d a = uv.row(triangles(t, 0)).transpose();
  const Eigen::Vector2d e1 = uv.row(triangles(t, 1)).transpose() - a;
  const Eigen::Vector2d e2 = uv.row(triangles(t, 2)).transpose() - a;
  const Eigen::Vector2d r = q - a;
  const double det = e1.x() * e2.y() - e1.y() * e2.x();
  const double b1 = (r.x() * e2.y() - r.y() * e2.x()) / det;
  const double b2 = (e1.x() * r.y() - e1.y() * r.x()) / det;
  return { 1.0 - b1 - b2, b1, b2 };
}

TEST(EmbedPatchOnUnitSquare, PlanarGridIsAffineRescaling)
{
  // Non-uniform spacing, a 2.5 x 1.5 rectangle, random diagonals, then rotated and moved in 3-D: mean-value weights
  // reproduce linear functions on a planar mesh, and the arc-length boundary is affine, so the embedding is the
  // affine rescaling ((x - x0) / W, (y - y0) / H).
  std::vector<double> xs(14);
  std::vector<double> ys(9);
  for (std::size_t i = 0; i < xs.size(); ++i)
  {
    xs[i] = 2.5 * std::pow(double(i) / double(xs.size() - 1), 1.4);
  }
  for (std::size_t j = 0; j < ys.size(); ++j)
  {
    const double s = double(j) / double(ys.size() - 1);
    ys[j] = 1.5 * (s + 0.08 * std::sin(2.0 * 3.14159265358979 * s));
  }
  Grid grid = MakeGrid(
    xs, ys, [](double, double) { return 0.0; }, 7u);
  const PointMatrix<3> planar = grid.Vertices;
  const Eigen::Matrix3d rotation =
    Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  for (Eigen::Index v = 0; v < grid.Vertices.rows(); ++v)
  {
    grid.Vertices.row(v) = (rotation * planar.row(v).transpose() + Eigen::Vector3d(3.0, -1.0, 2.0)).transpose();
  }
  const PointMatrix<2> uv = EmbedPatchOnUnitSquare(grid.Vertices, grid.Triangles, grid.Corners);
  ASSERT_EQ(uv.rows(), grid.Vertices.rows());
  double maxError = 0.0;
  for (Eigen::Index v = 0; v < uv.rows(); ++v)
  {
    maxError = std::max(maxError, std::abs(uv(v, 0) - planar(v, 0) / 2.5));
    maxError = std::max(maxError, std::abs(uv(v, 1) - planar(v, 1) / 1.5));
  }
  EXPECT_LT(maxError, 1e-12);
  for (Eigen::Index t = 0; t < grid.Triangles.rows(); ++t)
  {
    ASSERT_GT(DoubleArea(uv, grid.Triangles, t), 0.0) << "triangle " << t << " flipped";
  }
}

TEST(EmbedPatchOnUnitSquare, CurvedPatchHasNoFlipAndPinnedCorners)
{
  const Grid grid = MakeGrid(Uniform(31, 1.0), Uniform(27, 1.2), Bumps, 11u);
  const PointMatrix<2> uv = EmbedPatchOnUnitSquare(grid.Vertices, grid.Triangles, grid.Corners);
  const double square[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_EQ(uv(grid.Corners[std::size_t(k)], 0), square[k][0]) << "corner " << k;
    EXPECT_EQ(uv(grid.Corners[std::size_t(k)], 1), square[k][1]) << "corner " << k;
  }
  double minArea = std::numeric_limits<double>::infinity();
  double total = 0.0;
  for (Eigen::Index t = 0; t < grid.Triangles.rows(); ++t)
  {
    const double area = DoubleArea(uv, grid.Triangles, t);
    minArea = std::min(minArea, area);
    total += 0.5 * area;
  }
  EXPECT_GT(minArea, 0.0);
  EXPECT_NEAR(total, 1.0, 1e-12); // no flip and a bijective cover of the square
  // Boundary vertices on the sides (the bottom row on v = 0, ...), interior vertices strictly inside.
  const int nx = 31;
  const int ny = 27;
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const int v = j * nx + i;
      if (j == 0)
      {
        EXPECT_EQ(uv(v, 1), 0.0);
      }
      else if (j == ny - 1)
      {
        EXPECT_EQ(uv(v, 1), 1.0);
      }
      else if (i == 0)
      {
        EXPECT_EQ(uv(v, 0), 0.0);
      }
      else if (i == nx - 1)
      {
        EXPECT_EQ(uv(v, 0), 1.0);
      }
      else
      {
        EXPECT_TRUE(uv(v, 0) > 0.0 && uv(v, 0) < 1.0 && uv(v, 1) > 0.0 && uv(v, 1) < 1.0) << "vertex " << v;
      }
    }
  }
}

TEST(EmbedPatchWithBoundary, PlanarGridWithItsOwnCoordinatesIsTheIdentity)
{
  // Mean-value weights reproduce linear functions on a planar mesh: with the boundary held at (x, y) the interior
  // comes out at its own (x, y), whatever the boundary's shape (here a sheared, bent outline).
  Grid grid = MakeGrid(
    Uniform(12, 1.0), Uniform(10, 1.0), [](double, double) { return 0.0; }, 5u);
  for (Eigen::Index v = 0; v < grid.Vertices.rows(); ++v)
  {
    const double x = grid.Vertices(v, 0);
    const double y = grid.Vertices(v, 1);
    grid.Vertices.row(v) << x + 0.3 * y, y + 0.1 * x * x, 0.0;
  }
  PointMatrix<2> boundary = PointMatrix<2>::Constant(grid.Vertices.rows(), 2, std::nan(""));
  PointMatrix<2> expected = grid.Vertices.leftCols(2);
  for (Eigen::Index v = 0; v < grid.Vertices.rows(); ++v)
  {
    const int i = int(v % 12);
    const int j = int(v / 12);
    if (i == 0 || j == 0 || i == 11 || j == 9)
    {
      boundary.row(v) = expected.row(v);
    }
  }
  const PointMatrix<2> uv = EmbedPatchWithBoundary(grid.Vertices, grid.Triangles, boundary);
  EXPECT_LT((uv - expected).cwiseAbs().maxCoeff(), 1e-12);

  // A curved patch embedded with the boundary of its own unit-square embedding gives that embedding back.
  const Grid curved = MakeGrid(Uniform(21, 1.0), Uniform(17, 1.2), Bumps, 3u);
  const PointMatrix<2> square = EmbedPatchOnUnitSquare(curved.Vertices, curved.Triangles, curved.Corners);
  EXPECT_LT((EmbedPatchWithBoundary(curved.Vertices, curved.Triangles, square) - square).cwiseAbs().maxCoeff(), 1e-12);

  EXPECT_THROW(EmbedPatchWithBoundary(grid.Vertices, grid.Triangles, boundary.topRows(5)), InputError);
  PointMatrix<2> missing = boundary;
  missing.row(0).setConstant(std::nan(""));
  EXPECT_THROW(EmbedPatchWithBoundary(grid.Vertices, grid.Triangles, missing), InputError);
}

TEST(LocatePoints, MatchesBruteForceOn10kQueries)
{
  // The located mesh is the (non-uniform) embedding of the curved patch.
  const Grid grid = MakeGrid(Uniform(41, 1.0), Uniform(35, 1.2), Bumps, 5u);
  const PointMatrix<2> uv = EmbedPatchOnUnitSquare(grid.Vertices, grid.Triangles, grid.Corners);
  std::mt19937 random(42u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> pickTriangle(0, int(grid.Triangles.rows()) - 1);
  std::uniform_int_distribution<int> pickCorner(0, 2);
  const int count = 10000;
  PointMatrix<2> queries(count, 2);
  for (int q = 0; q < count; ++q)
  {
    if (q < 8000)
    {
      queries.row(q) << unit(random), unit(random);
    }
    else
    {
      // Edge midpoints and vertices: points shared by several triangles.
      const int t = pickTriangle(random);
      const int c = pickCorner(random);
      const Eigen::RowVector2d a = uv.row(grid.Triangles(t, c));
      const Eigen::RowVector2d b = uv.row(grid.Triangles(t, (c + 1) % 3));
      queries.row(q) = q < 9000 ? Eigen::RowVector2d(0.5 * (a + b)) : a;
    }
  }
  const std::vector<PointLocation> located = LocatePoints(uv, grid.Triangles, queries);
  ASSERT_EQ(located.size(), std::size_t(count));
  int sameTriangle = 0;
  for (int q = 0; q < count; ++q)
  {
    const Eigen::Vector2d query = queries.row(q).transpose();
    int brute = -1;
    double bruteDepth = -std::numeric_limits<double>::infinity();
    for (int t = 0; t < int(grid.Triangles.rows()); ++t)
    {
      const double depth = UnclampedBarycentric(uv, grid.Triangles, t, query).minCoeff();
      if (depth > bruteDepth)
      {
        bruteDepth = depth;
        brute = t;
      }
    }
    ASSERT_GE(bruteDepth, -1e-12) << "query " << q << " outside the square";
    const PointLocation & location = located[std::size_t(q)];
    ASSERT_GE(location.Triangle, 0) << "query " << q;
    EXPECT_NEAR(location.Barycentric.sum(), 1.0, 1e-12);
    Eigen::Vector2d reconstructed = Eigen::Vector2d::Zero();
    for (int c = 0; c < 3; ++c)
    {
      reconstructed += location.Barycentric(c) * uv.row(grid.Triangles(location.Triangle, c)).transpose();
    }
    EXPECT_LT((reconstructed - query).norm(), 1e-12) << "query " << q;
    if (location.Triangle == brute)
    {
      ++sameTriangle;
      EXPECT_LT((location.Barycentric - UnclampedBarycentric(uv, grid.Triangles, brute, query)).norm(), 1e-12)
        << "query " << q;
    }
    else
    {
      // On a shared edge or vertex: both triangles contain the point.
      EXPECT_GE(UnclampedBarycentric(uv, grid.Triangles, location.Triangle, query).minCoeff(), -1e-12)
        << "query " << q << ": triangle " << location.Triangle << ", brute force " << brute;
      EXPECT_LT(bruteDepth, 1e-12) << "query " << q << " strictly inside " << brute;
    }
  }
  EXPECT_GE(sameTriangle, 8000); // random points are almost never on an edge

  // Rounding outside the square: nearest triangle, clamped; far outside: -1.
  PointMatrix<2> outside(3, 2);
  outside << -1e-13, 0.37, 0.5, 1.0 + 1e-13, 5.0, 5.0;
  const std::vector<PointLocation> edge = LocatePoints(uv, grid.Triangles, outside);
  for (int q = 0; q < 2; ++q)
  {
    ASSERT_GE(edge[std::size_t(q)].Triangle, 0);
    EXPECT_GE(edge[std::size_t(q)].Barycentric.minCoeff(), 0.0);
    EXPECT_NEAR(edge[std::size_t(q)].Barycentric.sum(), 1.0, 1e-12);
  }
  EXPECT_EQ(edge[2].Triangle, -1);
}

TEST(LocatePoints, SliverFanNeedsWideningK)
{
  // A fan of 64 slivers from the apex (0.5, 1) to the segments of [0, 1] x {0}: near the apex the containing
  // triangle's centroid is far from the query, behind dozens of nearer centroids, so k must widen.
  const int segments = 64;
  PointMatrix<2> uv(segments + 2, 2);
  TriangleMatrix triangles(segments, 3);
  for (int i = 0; i <= segments; ++i)
  {
    uv.row(i) << double(i) / segments, 0.0;
  }
  uv.row(segments + 1) << 0.5, 1.0;
  for (int i = 0; i < segments; ++i)
  {
    triangles.row(i) << i, i + 1, segments + 1;
  }
  std::mt19937 random(8u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PointMatrix<2> queries(2000, 2);
  for (Eigen::Index q = 0; q < queries.rows(); ++q)
  {
    const double t = 0.9 + 0.1 * unit(random); // near the apex
    const double x = unit(random);
    queries.row(q) = (1.0 - t) * Eigen::RowVector2d(x, 0.0) + t * uv.row(segments + 1);
  }
  const std::vector<PointLocation> located = LocatePoints(uv, triangles, queries);
  for (Eigen::Index q = 0; q < queries.rows(); ++q)
  {
    int brute = -1;
    double bruteDepth = -std::numeric_limits<double>::infinity();
    for (int t = 0; t < segments; ++t)
    {
      const double depth = UnclampedBarycentric(uv, triangles, t, queries.row(q).transpose()).minCoeff();
      if (depth > bruteDepth)
      {
        bruteDepth = depth;
        brute = t;
      }
    }
    EXPECT_EQ(located[std::size_t(q)].Triangle, brute) << "query " << q;
  }
}

TEST(PatchResampling, HeightFieldToLinearInterpolationError)
{
  // z = A sin(a x) cos(b y) on a fine source grid (spacing h), parameterized by (x, y); targets on a coarser grid
  // jittered inside the square. Linear interpolation on a triangle errs by at most (M / 2) * sum_i l_i |p - v_i|^2
  // <= (M / 2) R^2, M a bound on the Hessian's spectral norm and R the circumradius; for the grid's right triangles
  // with legs h, R^2 = h^2 / 2, so |error| <= C h^2 with C = M / 4, M = A (a^2 + b^2) (Frobenius bound).
  const double amplitude = 0.3;
  const double a = 4.0;
  const double b = 3.0;
  const auto f = [&](double x, double y) { return amplitude * std::sin(a * x) * std::cos(b * y); };
  const int n = 81;
  const double h = 1.0 / (n - 1);
  const Grid source = MakeGrid(Uniform(n, 1.0), Uniform(n, 1.0), f, 3u);
  const PointMatrix<2> sourceUV = source.Vertices.leftCols<2>();

  const int m = 23;
  const Grid coarse = MakeGrid(Uniform(m, 1.0), Uniform(m, 1.0), f, 9u);
  PointMatrix<2> targetUV = coarse.Vertices.leftCols<2>();
  std::mt19937 random(17u);
  std::uniform_real_distribution<double> jitter(-0.3 / (m - 1), 0.3 / (m - 1));
  for (Eigen::Index v = 0; v < targetUV.rows(); ++v)
  {
    for (int d = 0; d < 2; ++d)
    {
      if (targetUV(v, d) > 0.0 && targetUV(v, d) < 1.0)
      {
        targetUV(v, d) += jitter(random);
      }
    }
  }
  const PointMatrix<3> resampled = ResamplePatch(source.Vertices, sourceUV, source.Triangles, targetUV);
  ASSERT_EQ(resampled.rows(), targetUV.rows());
  const double bound = amplitude * (a * a + b * b) / 4.0 * h * h;
  double maxPlanar = 0.0;
  double maxHeight = 0.0;
  for (Eigen::Index v = 0; v < targetUV.rows(); ++v)
  {
    maxPlanar = std::max(maxPlanar, (resampled.row(v).head<2>() - targetUV.row(v)).norm());
    maxHeight = std::max(maxHeight, std::abs(resampled(v, 2) - f(targetUV(v, 0), targetUV(v, 1))));
  }
  EXPECT_LT(maxPlanar, 1e-12); // x and y are linear: reproduced exactly
  EXPECT_LT(maxHeight, bound) << "C h^2 = " << bound;
  EXPECT_GT(maxHeight, 1e-3 * bound); // the targets are off the source vertices: some interpolation error is seen

  // Resampling on the source's own parameterization returns the source.
  const PointMatrix<3> same = ResamplePatch(source.Vertices, sourceUV, source.Triangles, sourceUV);
  EXPECT_LT((same - source.Vertices).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PatchResampling, EmbeddedPatchesOfOneSurface)
{
  // The thesis' use: two meshings of one patch, each embedded on the unit square; the fine one resampled at the
  // coarse one's embedded vertices lands on the surface (here the height field), within the fine mesh's
  // interpolation error plus the mismatch of the two embeddings along the surface (both small).
  const auto f = [](double x, double y) { return 0.2 * std::sin(3.0 * x) * std::cos(2.0 * y); };
  const Grid fine = MakeGrid(Uniform(61, 1.0), Uniform(61, 1.0), f, 21u);
  const Grid coarse = MakeGrid(Uniform(15, 1.0), Uniform(15, 1.0), f, 22u);
  const PointMatrix<2> fineUV = EmbedPatchOnUnitSquare(fine.Vertices, fine.Triangles, fine.Corners);
  const PointMatrix<2> coarseUV = EmbedPatchOnUnitSquare(coarse.Vertices, coarse.Triangles, coarse.Corners);
  const PointMatrix<3> resampled = ResamplePatch(fine.Vertices, fineUV, fine.Triangles, coarseUV);
  double maxOffSurface = 0.0;
  double maxAlong = 0.0;
  for (Eigen::Index v = 0; v < resampled.rows(); ++v)
  {
    maxOffSurface = std::max(maxOffSurface, std::abs(resampled(v, 2) - f(resampled(v, 0), resampled(v, 1))));
    maxAlong = std::max(maxAlong, (resampled.row(v) - coarse.Vertices.row(v)).norm());
  }
  // Interpolation error bound as above: A (a^2 + b^2) / 4 h^2 with h = 1/60.
  EXPECT_LT(maxOffSurface, 0.2 * 13.0 / 4.0 / 3600.0);
  EXPECT_LT(maxAlong, 0.02); // embeddings of two meshings nearly agree
  // Corners land on corners exactly.
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_LT(
      (resampled.row(coarse.Corners[std::size_t(k)]) - coarse.Vertices.row(coarse.Corners[std::size_t(k)])).norm(),
      1e-12);
  }
}

TEST(EmbedPatchOnUnitSquare, BadInputThrowsInputError)
{
  const Grid grid = MakeGrid(Uniform(5, 1.0), Uniform(4, 1.0), Bumps, 1u);
  const auto embed = [&](const std::array<int, 4> & corners, const TriangleMatrix & triangles)
  { return InputErrorMessage([&] { EmbedPatchOnUnitSquare(grid.Vertices, triangles, corners); }); };
  EXPECT_TRUE(Contains(embed({ 0, 4, 19, 6 }, grid.Triangles), "not on the patch boundary")); // 6 is interior
  EXPECT_TRUE(Contains(embed({ 0, 4, 19, 20 }, grid.Triangles), "out of range"));
  EXPECT_TRUE(Contains(embed({ -1, 4, 19, 15 }, grid.Triangles), "out of range"));
  EXPECT_TRUE(Contains(embed({ 0, 4, 4, 15 }, grid.Triangles), "same vertex"));
  EXPECT_TRUE(Contains(embed({ 0, 15, 19, 4 }, grid.Triangles), "order")); // clockwise
  TriangleMatrix bad = grid.Triangles;
  bad(3, 1) = 99;
  EXPECT_TRUE(Contains(embed(grid.Corners, bad), "out of range"));
  // Corners 1, 2, 3, 4 put the grid corner 0 (and 15, 19) on the straight side from 4 round to 1. Its cell split along
  // 1-5 makes the interior edge 1-5 a chord of that side, and the triangle (0, 1, 5) degenerate: rejected by name.
  // Split along 0-6 instead, the same corners embed without a flip.
  TriangleMatrix chord = grid.Triangles;
  chord.row(0) << 0, 1, 5;
  chord.row(1) << 1, 6, 5;
  EXPECT_TRUE(Contains(embed({ 1, 2, 3, 4 }, chord), "interior edge (1, 5)")) << embed({ 1, 2, 3, 4 }, chord);
  chord.row(0) << 0, 1, 6;
  chord.row(1) << 0, 6, 5;
  // The grid corners 15 and 19 are on that side too: their cells must not be split along 10-16 and 14-18 either.
  chord.row(16) << 10, 11, 15;
  chord.row(17) << 11, 16, 15;
  chord.row(22) << 13, 14, 19;
  chord.row(23) << 13, 19, 18;
  EXPECT_EQ(embed({ 1, 2, 3, 4 }, chord), "");
  const PointMatrix<2> uv = EmbedPatchOnUnitSquare(grid.Vertices, chord, { 1, 2, 3, 4 });
  for (Eigen::Index t = 0; t < chord.rows(); ++t)
  {
    EXPECT_GT(DoubleArea(uv, chord, t), 0.0) << "triangle " << t;
  }
}

TEST(PatchResampling, BadInputThrowsInputError)
{
  const Grid grid = MakeGrid(Uniform(5, 1.0), Uniform(4, 1.0), Bumps, 1u);
  const PointMatrix<2> uv = grid.Vertices.leftCols<2>();
  TriangleMatrix bad = grid.Triangles;
  bad(0, 2) = -3;
  EXPECT_TRUE(Contains(InputErrorMessage([&] { LocatePoints(uv, bad, uv); }), "out of range"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { LocatePoints(uv, TriangleMatrix(0, 3), uv); }), "no triangles"));
  PointMatrix<2> nan = uv;
  nan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorMessage([&] { LocatePoints(uv, grid.Triangles, nan); }), "not finite"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ResamplePatch(grid.Vertices, uv, bad, uv); }), "out of range"));
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { ResamplePatch(grid.Vertices.topRows(5), uv, grid.Triangles, uv); }), "uv rows"));
  PointMatrix<2> far = uv;
  far.row(7) << 3.0, 0.5;
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { ResamplePatch(grid.Vertices, uv, grid.Triangles, far); }), "target vertex 7"));
}

} // namespace
