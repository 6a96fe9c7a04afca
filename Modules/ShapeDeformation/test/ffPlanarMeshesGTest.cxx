// The Eq. 5.10 edge reconstruction (exact reproduction of affine maps, the anchor translation, fixed vertices, the
// least-squares property for inconsistent Jacobians) and the planar meshing helpers (rectangle and inside-grid
// triangulations, point insertion), checked against expectations computed independently in this file.
#include "ffEdgeReconstruction.h"
#include "ffPlanarMeshes.h"

#include "ffInputErrorMessage.h"

#include <Eigen/LU>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace
{
using namespace foldfree;
using foldfree::testing::Contains;
using foldfree::testing::InputErrorMessage;

// A uniform double in [lo, hi] from a fixed-seed mt19937 (whose output, unlike std::uniform_real_distribution's, the
// standard fixes).
double
Uniform(std::mt19937 & random, double lo, double hi)
{
  return lo + (hi - lo) * double(random()) / 4294967295.0;
}

// An (nx + 1) x (ny + 1) vertex grid over [0, nx h] x [0, ny h] with two counter-clockwise triangles per cell, the
// diagonal alternating from cell to cell. Every interior vertex moves by up to jitter * h along each axis; boundary
// vertices stay put. jitter <= 0.2 keeps every triangle counter-clockwise (a vertex moves by at most 0.2 sqrt(2) h,
// the smallest height is h / sqrt(2)).
PlanarMesh
JitteredGrid(int nx, int ny, double h, double jitter, unsigned seed)
{
  PlanarMesh mesh;
  mesh.Vertices.resize((nx + 1) * (ny + 1), 2);
  std::mt19937 random(seed);
  for (int j = 0; j <= ny; ++j)
  {
    for (int i = 0; i <= nx; ++i)
    {
      double x = h * i;
      double y = h * j;
      if (i > 0 && i < nx && j > 0 && j < ny)
      {
        x += jitter * h * Uniform(random, -1.0, 1.0);
        y += jitter * h * Uniform(random, -1.0, 1.0);
      }
      mesh.Vertices.row(j * (nx + 1) + i) << x, y;
    }
  }
  mesh.Triangles.resize(2 * nx * ny, 3);
  int t = 0;
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const int a = j * (nx + 1) + i; // lower left; b lower right, c upper right, d upper left
      const int b = a + 1;
      const int c = a + nx + 2;
      const int d = a + nx + 1;
      if ((i + j) % 2 == 0)
      {
        mesh.Triangles.row(t++) << a, b, c;
        mesh.Triangles.row(t++) << a, c, d;
      }
      else
      {
        mesh.Triangles.row(t++) << a, b, d;
        mesh.Triangles.row(t++) << b, c, d;
      }
    }
  }
  return mesh;
}

double
SignedArea(const PlanarMesh & mesh, Eigen::Index t)
{
  const Eigen::RowVector2d a = mesh.Vertices.row(mesh.Triangles(t, 0));
  const Eigen::RowVector2d b = mesh.Vertices.row(mesh.Triangles(t, 1));
  const Eigen::RowVector2d c = mesh.Vertices.row(mesh.Triangles(t, 2));
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
}

double
TotalArea(const PlanarMesh & mesh)
{
  double area = 0.0;
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    area += SignedArea(mesh, t);
  }
  return area;
}

// Every triangle counter-clockwise with an area above `minimum`, and every index in range.
void
ExpectCounterClockwise(const PlanarMesh & mesh, double minimum = 0.0)
{
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      ASSERT_GE(mesh.Triangles(t, c), 0) << "triangle " << t;
      ASSERT_LT(mesh.Triangles(t, c), mesh.Vertices.rows()) << "triangle " << t;
    }
    EXPECT_GT(SignedArea(mesh, t), minimum) << "triangle " << t;
  }
}

std::map<std::pair<int, int>, int>
DirectedEdgeCounts(const PlanarMesh & mesh)
{
  std::map<std::pair<int, int>, int> counts;
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      ++counts[{ mesh.Triangles(t, c), mesh.Triangles(t, (c + 1) % 3) }];
    }
  }
  return counts;
}

std::map<std::pair<int, int>, int>
UndirectedEdgeCounts(const PlanarMesh & mesh)
{
  std::map<std::pair<int, int>, int> counts;
  for (const auto & [edge, count] : DirectedEdgeCounts(mesh))
  {
    counts[{ std::min(edge.first, edge.second), std::max(edge.first, edge.second) }] += count;
  }
  return counts;
}

// A conforming triangulation of the rectangle [0, width] x [0, height]: every directed edge at most once, an edge
// along the rectangle's boundary in exactly one triangle, every other edge in exactly two.
void
ExpectConformingRectangle(const PlanarMesh & mesh, double width, double height)
{
  for (const auto & [edge, count] : DirectedEdgeCounts(mesh))
  {
    EXPECT_EQ(count, 1) << "directed edge " << edge.first << " -> " << edge.second;
  }
  const auto onSameSide = [&](int u, int v)
  {
    const auto & p = mesh.Vertices;
    return (p(u, 0) == 0.0 && p(v, 0) == 0.0) || (p(u, 0) == width && p(v, 0) == width) ||
           (p(u, 1) == 0.0 && p(v, 1) == 0.0) || (p(u, 1) == height && p(v, 1) == height);
  };
  for (const auto & [edge, count] : UndirectedEdgeCounts(mesh))
  {
    EXPECT_EQ(count, onSameSide(edge.first, edge.second) ? 1 : 2) << "edge " << edge.first << " - " << edge.second;
  }
}

// How many triangles use vertex v.
int
Valence(const PlanarMesh & mesh, int v)
{
  int count = 0;
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    count += int(mesh.Triangles(t, 0) == v || mesh.Triangles(t, 1) == v || mesh.Triangles(t, 2) == v);
  }
  return count;
}

// The row of `vertices` at (x, y) exactly, -1 if none, -2 if several.
int
FindVertex(const PointMatrix<2> & vertices, double x, double y)
{
  int found = -1;
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
  {
    if (vertices(v, 0) == x && vertices(v, 1) == y)
    {
      found = found == -1 ? int(v) : -2;
    }
  }
  return found;
}

// Y = X M^T + t, row by row.
PointMatrix<2>
Affine(const PointMatrix<2> & x, const Eigen::Matrix2d & m, const Eigen::RowVector2d & t)
{
  PointMatrix<2> y(x.rows(), 2);
  for (Eigen::Index v = 0; v < x.rows(); ++v)
  {
    y.row(v) = (m * x.row(v).transpose()).transpose() + t;
  }
  return y;
}

// The Eq. 5.10 energy, straight from the formula.
double
Energy(const PlanarMesh & rest, const PointMatrix<2> & y, const TriangleJacobians & jacobians)
{
  double energy = 0.0;
  for (Eigen::Index t = 0; t < rest.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int i = rest.Triangles(t, c);
      const int j = rest.Triangles(t, (c + 1) % 3);
      const Eigen::Vector2d r = (y.row(j) - y.row(i)).transpose() -
                                jacobians[std::size_t(t)] * (rest.Vertices.row(j) - rest.Vertices.row(i)).transpose();
      energy += r.squaredNorm();
    }
  }
  return energy;
}

// The gradient of Energy with respect to every vertex.
PointMatrix<2>
EnergyGradient(const PlanarMesh & rest, const PointMatrix<2> & y, const TriangleJacobians & jacobians)
{
  PointMatrix<2> gradient = PointMatrix<2>::Zero(y.rows(), 2);
  for (Eigen::Index t = 0; t < rest.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int i = rest.Triangles(t, c);
      const int j = rest.Triangles(t, (c + 1) % 3);
      const Eigen::RowVector2d r =
        y.row(j) - y.row(i) -
        (jacobians[std::size_t(t)] * (rest.Vertices.row(j) - rest.Vertices.row(i)).transpose()).transpose();
      gradient.row(j) += 2.0 * r;
      gradient.row(i) -= 2.0 * r;
    }
  }
  return gradient;
}

TriangleJacobians
RandomJacobians(Eigen::Index count, unsigned seed)
{
  std::mt19937 random(seed);
  TriangleJacobians jacobians(static_cast<std::size_t>(count));
  for (auto & a : jacobians)
  {
    a << Uniform(random, -2.0, 2.0), Uniform(random, -2.0, 2.0), Uniform(random, -2.0, 2.0), Uniform(random, -2.0, 2.0);
  }
  return jacobians;
}

Eigen::RowVector2d
MeanOfRows(const PointMatrix<2> & y, const std::vector<int> & rows)
{
  Eigen::RowVector2d mean = Eigen::RowVector2d::Zero();
  for (const int v : rows)
  {
    mean += y.row(v);
  }
  return mean / double(rows.size());
}

// Perturbing any one of the `movable` vertices by +-delta in x or y does not lower the energy.
void
ExpectLocalMinimum(const PlanarMesh & rest,
                   const PointMatrix<2> & y,
                   const TriangleJacobians & jacobians,
                   const std::vector<int> & movable)
{
  const double delta = 1e-4;
  const double energy = Energy(rest, y, jacobians);
  for (const int v : movable)
  {
    for (int axis = 0; axis < 2; ++axis)
    {
      for (const double sign : { -1.0, 1.0 })
      {
        PointMatrix<2> perturbed = y;
        perturbed(v, axis) += sign * delta;
        EXPECT_GE(Energy(rest, perturbed, jacobians), energy) << "vertex " << v << " axis " << axis << " " << sign;
      }
    }
  }
}

// ------------------------------------------------------------------------------------------------------------------
// EdgeReconstruction and ComputeTriangleJacobians

struct AffineCase
{
  std::string Name;
  Eigen::Matrix2d M;
  Eigen::RowVector2d T;
};

std::vector<AffineCase>
AffineCases()
{
  Eigen::Matrix2d preserving, reflecting;
  preserving << 1.3, -0.4, 0.7, 0.9; // det 1.45
  reflecting << 0.8, 1.1, 0.6, -0.5; // det -1.06
  return { { "det > 0", preserving, Eigen::RowVector2d(2.5, -1.75) },
           { "det < 0", reflecting, Eigen::RowVector2d(-3.0, 0.5) } };
}

TEST(EdgeReconstruction, JacobiansOfAnAffineMapAreItsMatrix)
{
  const PlanarMesh mesh = JitteredGrid(7, 5, 0.3, 0.2, 11u);
  for (const AffineCase & affine : AffineCases())
  {
    SCOPED_TRACE(affine.Name);
    ASSERT_GT(affine.M.determinant() * (affine.Name == "det > 0" ? 1.0 : -1.0), 0.0);
    const PointMatrix<2> y = Affine(mesh.Vertices, affine.M, affine.T);
    const TriangleJacobians jacobians = ComputeTriangleJacobians(mesh.Vertices, y, mesh.Triangles);
    ASSERT_EQ(Eigen::Index(jacobians.size()), mesh.Triangles.rows());
    for (std::size_t t = 0; t < jacobians.size(); ++t)
    {
      EXPECT_LE((jacobians[t] - affine.M).cwiseAbs().maxCoeff(), 1e-12) << "triangle " << t;
    }
  }
}

TEST(EdgeReconstruction, JacobiansOfAGeneralMapMapTheEdges)
{
  // A non-affine deformed mesh: each triangle's Jacobian must map its two rest edges from vertex 0 onto the deformed
  // ones (and hence the third edge too).
  const PlanarMesh mesh = JitteredGrid(4, 4, 1.0, 0.2, 3u);
  PointMatrix<2> y(mesh.Vertices.rows(), 2);
  for (Eigen::Index v = 0; v < y.rows(); ++v)
  {
    const double px = mesh.Vertices(v, 0);
    const double py = mesh.Vertices(v, 1);
    y.row(v) << px + 0.1 * py * py, py - 0.05 * px * px * px;
  }
  const TriangleJacobians jacobians = ComputeTriangleJacobians(mesh.Vertices, y, mesh.Triangles);
  ASSERT_EQ(Eigen::Index(jacobians.size()), mesh.Triangles.rows());
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int i = mesh.Triangles(t, c);
      const int j = mesh.Triangles(t, (c + 1) % 3);
      const Eigen::Vector2d mapped =
        jacobians[std::size_t(t)] * (mesh.Vertices.row(j) - mesh.Vertices.row(i)).transpose();
      EXPECT_LE((mapped - (y.row(j) - y.row(i)).transpose()).cwiseAbs().maxCoeff(), 1e-12) << "triangle " << t;
    }
  }
}

TEST(EdgeReconstruction, SolveReproducesAnAffineMap)
{
  const PlanarMesh mesh = JitteredGrid(8, 6, 0.25, 0.2, 7u);
  const EdgeReconstruction reconstruction(mesh.Vertices, mesh.Triangles, {});
  for (const AffineCase & affine : AffineCases())
  {
    SCOPED_TRACE(affine.Name);
    const PointMatrix<2> y = Affine(mesh.Vertices, affine.M, affine.T);
    const TriangleJacobians jacobians = ComputeTriangleJacobians(mesh.Vertices, y, mesh.Triangles);
    for (const std::vector<int> & anchors : { std::vector<int>{ 0 },
                                              std::vector<int>{ 5, 17, 40, 62 },
                                              std::vector<int>{ int(mesh.Vertices.rows()) - 1 } })
    {
      const PointMatrix<2> result = reconstruction.Solve(jacobians, anchors, MeanOfRows(y, anchors));
      ASSERT_EQ(result.rows(), y.rows());
      EXPECT_LE((result - y).cwiseAbs().maxCoeff(), 1e-10) << "anchors starting with " << anchors.front();
    }
    // No anchors: the mean of all vertices.
    const PointMatrix<2> result = reconstruction.Solve(jacobians, {}, y.colwise().mean());
    EXPECT_LE((result - y).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(EdgeReconstruction, SolveHonoursTheAnchorMean)
{
  const PlanarMesh mesh = JitteredGrid(6, 6, 0.5, 0.2, 21u);
  const EdgeReconstruction reconstruction(mesh.Vertices, mesh.Triangles, {});
  const TriangleJacobians jacobians = RandomJacobians(mesh.Triangles.rows(), 99u);
  const std::vector<int> anchors{ 3, 10, 11, 30, 48 };
  const Eigen::RowVector2d target(-7.25, 13.5);
  const PointMatrix<2> result = reconstruction.Solve(jacobians, anchors, target);
  EXPECT_LE((MeanOfRows(result, anchors) - target).cwiseAbs().maxCoeff(), 1e-12);

  // Another anchor set and mean: the same shape, translated.
  const std::vector<int> others{ 0, 48 };
  const Eigen::RowVector2d otherTarget(100.0, -0.125);
  const PointMatrix<2> moved = reconstruction.Solve(jacobians, others, otherTarget);
  EXPECT_LE((MeanOfRows(moved, others) - otherTarget).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::RowVector2d shift = moved.row(0) - result.row(0);
  for (Eigen::Index v = 0; v < result.rows(); ++v)
  {
    EXPECT_LE((moved.row(v) - result.row(v) - shift).cwiseAbs().maxCoeff(), 1e-10) << "vertex " << v;
  }

  // Empty anchors: the mean of all vertices.
  const PointMatrix<2> all = reconstruction.Solve(jacobians, {}, target);
  const Eigen::RowVector2d mean = all.colwise().mean();
  EXPECT_LE((mean - target).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(EdgeReconstruction, SolveWithFixedReproducesAnAffineMap)
{
  const PlanarMesh mesh = JitteredGrid(8, 6, 0.25, 0.2, 8u);
  for (const std::vector<int> & fixed :
       { std::vector<int>{ 30 }, std::vector<int>{ 0, 8, 54, 62 }, std::vector<int>{ 62, 13, 27, 44, 9, 1 } })
  {
    const EdgeReconstruction reconstruction(mesh.Vertices, mesh.Triangles, fixed);
    for (const AffineCase & affine : AffineCases())
    {
      SCOPED_TRACE(affine.Name + ", " + std::to_string(fixed.size()) + " fixed");
      const PointMatrix<2> y = Affine(mesh.Vertices, affine.M, affine.T);
      const TriangleJacobians jacobians = ComputeTriangleJacobians(mesh.Vertices, y, mesh.Triangles);
      PointMatrix<2> positions(Eigen::Index(fixed.size()), 2);
      for (std::size_t k = 0; k < fixed.size(); ++k)
      {
        positions.row(Eigen::Index(k)) = y.row(fixed[k]);
      }
      const PointMatrix<2> result = reconstruction.SolveWithFixed(jacobians, positions);
      ASSERT_EQ(result.rows(), y.rows());
      EXPECT_LE((result - y).cwiseAbs().maxCoeff(), 1e-10);
    }
  }
}

TEST(EdgeReconstruction, SolveIsALeastSquaresMinimizerForInconsistentJacobians)
{
  const PlanarMesh mesh = JitteredGrid(5, 4, 0.5, 0.2, 5u);
  const TriangleJacobians jacobians = RandomJacobians(mesh.Triangles.rows(), 1234u);
  const EdgeReconstruction reconstruction(mesh.Vertices, mesh.Triangles, {});
  const PointMatrix<2> result = reconstruction.Solve(jacobians, { 2, 9 }, Eigen::RowVector2d(1.0, 2.0));

  // Not trivially exact: the random field is not a gradient, so the energy is well above zero.
  EXPECT_GT(Energy(mesh, result, jacobians), 1e-2);
  // The normal equations, from the formula.
  EXPECT_LE(EnergyGradient(mesh, result, jacobians).cwiseAbs().maxCoeff(), 1e-9);
  std::vector<int> all(std::size_t(mesh.Vertices.rows()));
  for (std::size_t v = 0; v < all.size(); ++v)
  {
    all[v] = int(v);
  }
  ExpectLocalMinimum(mesh, result, jacobians, all);
}

TEST(EdgeReconstruction, SolveWithFixedIsALeastSquaresMinimizerForInconsistentJacobians)
{
  const PlanarMesh mesh = JitteredGrid(5, 4, 0.5, 0.2, 6u);
  const TriangleJacobians jacobians = RandomJacobians(mesh.Triangles.rows(), 4321u);
  const std::vector<int> fixed{ 0, 5, 24, 29, 14 };
  const EdgeReconstruction reconstruction(mesh.Vertices, mesh.Triangles, fixed);
  PointMatrix<2> positions(5, 2);
  positions << 0.0, 0.0, 3.0, 0.5, -0.5, 2.0, 2.5, 2.5, 1.0, 1.25;
  const PointMatrix<2> result = reconstruction.SolveWithFixed(jacobians, positions);
  ASSERT_EQ(result.rows(), mesh.Vertices.rows());
  for (std::size_t k = 0; k < fixed.size(); ++k)
  {
    EXPECT_EQ(result.row(fixed[k]), positions.row(Eigen::Index(k))) << "fixed vertex " << fixed[k];
  }
  const PointMatrix<2> gradient = EnergyGradient(mesh, result, jacobians);
  std::vector<int> unfixed;
  for (int v = 0; v < int(mesh.Vertices.rows()); ++v)
  {
    if (std::find(fixed.begin(), fixed.end(), v) == fixed.end())
    {
      unfixed.push_back(v);
      EXPECT_LE(gradient.row(v).cwiseAbs().maxCoeff(), 1e-9) << "vertex " << v;
    }
  }
  ExpectLocalMinimum(mesh, result, jacobians, unfixed);
}

TEST(EdgeReconstruction, BadInputThrowsInputError)
{
  const PlanarMesh mesh = JitteredGrid(3, 3, 1.0, 0.1, 2u);
  const int n = int(mesh.Vertices.rows());
  const TriangleJacobians jacobians(std::size_t(mesh.Triangles.rows()), Eigen::Matrix2d::Identity());
  const TriangleJacobians shortJacobians(std::size_t(mesh.Triangles.rows() - 1), Eigen::Matrix2d::Identity());
  const TriangleJacobians longJacobians(std::size_t(mesh.Triangles.rows() + 1), Eigen::Matrix2d::Identity());

  const EdgeReconstruction translated(mesh.Vertices, mesh.Triangles, {});
  ASSERT_NO_THROW(translated.Solve(jacobians, {}, Eigen::RowVector2d::Zero()));
  EXPECT_THROW(translated.Solve(shortJacobians, {}, Eigen::RowVector2d::Zero()), InputError);
  EXPECT_THROW(translated.Solve(longJacobians, {}, Eigen::RowVector2d::Zero()), InputError);
  EXPECT_THROW(translated.Solve({}, {}, Eigen::RowVector2d::Zero()), InputError);

  const std::vector<int> fixed{ 0, n - 1 };
  const EdgeReconstruction held(mesh.Vertices, mesh.Triangles, fixed);
  const PointMatrix<2> positions = PointMatrix<2>::Zero(2, 2);
  ASSERT_NO_THROW(held.SolveWithFixed(jacobians, positions));
  EXPECT_THROW(held.SolveWithFixed(shortJacobians, positions), InputError);
  EXPECT_THROW(held.SolveWithFixed(longJacobians, positions), InputError);
  EXPECT_THROW(held.SolveWithFixed(jacobians, PointMatrix<2>::Zero(3, 2)), InputError);
  // Solve on a system with fixed vertices.
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { held.Solve(jacobians, {}, Eigen::RowVector2d::Zero()); }), "SolveWithFixed"));

  // Fixed indices out of range.
  EXPECT_TRUE(Contains(InputErrorMessage(
                         [&] {
                           const EdgeReconstruction bad(mesh.Vertices, mesh.Triangles, { 1, n });
                         }),
                       std::to_string(n)));
  EXPECT_THROW(EdgeReconstruction bad(mesh.Vertices, mesh.Triangles, { -1 }), InputError);
  EXPECT_THROW(EdgeReconstruction bad(mesh.Vertices, mesh.Triangles, { n + 100 }), InputError);
}

// ------------------------------------------------------------------------------------------------------------------
// TriangulateRectangle and TriangulateInsideGrid

// The sorted distinct values of one coordinate.
std::vector<double>
DistinctCoordinates(const PointMatrix<2> & vertices, int axis)
{
  std::set<double> values;
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
  {
    values.insert(vertices(v, axis));
  }
  return { values.begin(), values.end() };
}

TEST(PlanarMesh, RectangleCountsOrientationAndArea)
{
  const PlanarMesh mesh = TriangulateRectangle(10.0, 6.0, 2.0);
  ASSERT_EQ(mesh.Vertices.rows(), 6 * 4);
  ASSERT_EQ(mesh.Triangles.rows(), 2 * 5 * 3);
  ExpectCounterClockwise(mesh);
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    EXPECT_DOUBLE_EQ(SignedArea(mesh, t), 2.0) << "triangle " << t; // half a 2 x 2 cell
  }
  EXPECT_NEAR(TotalArea(mesh), 60.0, 1e-12);
  // Each grid point exactly once.
  for (int j = 0; j <= 3; ++j)
  {
    for (int i = 0; i <= 5; ++i)
    {
      EXPECT_GE(FindVertex(mesh.Vertices, 2.0 * i, 2.0 * j), 0) << "grid point " << i << ", " << j;
    }
  }
  ExpectConformingRectangle(mesh, 10.0, 6.0);
}

TEST(PlanarMesh, RectangleWithANonMultipleStepHasANarrowerLastColumn)
{
  const PlanarMesh mesh = TriangulateRectangle(5.0, 3.0, 2.0);
  EXPECT_EQ(DistinctCoordinates(mesh.Vertices, 0), (std::vector<double>{ 0.0, 2.0, 4.0, 5.0 }));
  EXPECT_EQ(DistinctCoordinates(mesh.Vertices, 1), (std::vector<double>{ 0.0, 2.0, 3.0 }));
  ASSERT_EQ(mesh.Vertices.rows(), 4 * 3);
  ASSERT_EQ(mesh.Triangles.rows(), 2 * 3 * 2);
  ExpectCounterClockwise(mesh);
  EXPECT_NEAR(TotalArea(mesh), 15.0, 1e-12);
  // The triangles of the last column: width 1.
  int lastColumn = 0;
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    double lo = 1e300, hi = -1e300;
    for (int c = 0; c < 3; ++c)
    {
      lo = std::min(lo, mesh.Vertices(mesh.Triangles(t, c), 0));
      hi = std::max(hi, mesh.Vertices(mesh.Triangles(t, c), 0));
    }
    if (hi == 5.0)
    {
      ++lastColumn;
      EXPECT_EQ(lo, 4.0) << "triangle " << t;
    }
  }
  EXPECT_EQ(lastColumn, 2 * 2);
  ExpectConformingRectangle(mesh, 5.0, 3.0);
}

TEST(PlanarMesh, RectangleWithAnInexactStepHasNoSliver)
{
  // 10 * 0.1 accumulates to 0.9999999999999999: no extra grid line next to 1.
  const PlanarMesh mesh = TriangulateRectangle(1.0, 0.5, 0.1);
  EXPECT_EQ(DistinctCoordinates(mesh.Vertices, 0).size(), 11u);
  EXPECT_EQ(DistinctCoordinates(mesh.Vertices, 1).size(), 6u);
  EXPECT_EQ(mesh.Vertices.rows(), 11 * 6);
  EXPECT_EQ(mesh.Triangles.rows(), 2 * 10 * 5);
  ExpectCounterClockwise(mesh, 0.004);
  EXPECT_NEAR(TotalArea(mesh), 0.5, 1e-12);

  // An extent a hair above a multiple of the step: the last cell is a hair wider, not a sliver column.
  const double wide = 4.0 + 1e-12;
  const PlanarMesh hair = TriangulateRectangle(wide, 2.0, 1.0);
  EXPECT_EQ(DistinctCoordinates(hair.Vertices, 0), (std::vector<double>{ 0.0, 1.0, 2.0, 3.0, wide }));
  EXPECT_EQ(hair.Triangles.rows(), 2 * 4 * 2);
  ExpectCounterClockwise(hair, 0.49);
  EXPECT_NEAR(TotalArea(hair), 2.0 * wide, 1e-12);
}

TEST(PlanarMesh, RectangleWithAStepWiderThanItIsOneCell)
{
  const PlanarMesh mesh = TriangulateRectangle(1.5, 0.5, 5.0);
  EXPECT_EQ(DistinctCoordinates(mesh.Vertices, 0), (std::vector<double>{ 0.0, 1.5 }));
  EXPECT_EQ(DistinctCoordinates(mesh.Vertices, 1), (std::vector<double>{ 0.0, 0.5 }));
  EXPECT_EQ(mesh.Vertices.rows(), 4);
  EXPECT_EQ(mesh.Triangles.rows(), 2);
  ExpectCounterClockwise(mesh);
  EXPECT_NEAR(TotalArea(mesh), 0.75, 1e-15);
  ExpectConformingRectangle(mesh, 1.5, 0.5);
}

TEST(PlanarMesh, InsideGridKeepsTheCellsInsideADisk)
{
  const double width = 10.0, height = 9.0, step = 0.7; // non-multiple: lines ..., 9.1, 9.8, 10 and ..., 8.4, 9
  const double cx = 7.0, cy = 5.5, radius = 3.6;       // clipped by the right and top sides: narrow cells kept
  const auto inside = [&](double x, double y) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) <= radius * radius; };
  const PlanarMesh mesh = TriangulateInsideGrid(width, height, step, inside, "disk");

  // Brute force: the grid lines, the cells with four corners inside, their corners and their area.
  std::vector<double> xs, ys;
  for (int k = 0; 0.7 * k < width - 1e-9; ++k)
  {
    xs.push_back(0.7 * k);
  }
  xs.push_back(width);
  for (int k = 0; 0.7 * k < height - 1e-9; ++k)
  {
    ys.push_back(0.7 * k);
  }
  ys.push_back(height);
  int cells = 0;
  double area = 0.0;
  std::set<std::pair<std::size_t, std::size_t>> corners;
  for (std::size_t j = 0; j + 1 < ys.size(); ++j)
  {
    for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    {
      if (inside(xs[i], ys[j]) && inside(xs[i + 1], ys[j]) && inside(xs[i], ys[j + 1]) && inside(xs[i + 1], ys[j + 1]))
      {
        ++cells;
        area += (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]);
        corners.insert({ i, j });
        corners.insert({ i + 1, j });
        corners.insert({ i, j + 1 });
        corners.insert({ i + 1, j + 1 });
      }
    }
  }
  ASSERT_GT(cells, 20);
  EXPECT_EQ(mesh.Triangles.rows(), 2 * cells);
  EXPECT_EQ(mesh.Vertices.rows(), Eigen::Index(corners.size()));
  ExpectCounterClockwise(mesh);
  EXPECT_NEAR(TotalArea(mesh), area, 1e-9);

  // Every vertex inside, at a kept corner (to rounding of the grid lines), and used by some triangle.
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    const double x = mesh.Vertices(v, 0);
    const double y = mesh.Vertices(v, 1);
    EXPECT_TRUE(inside(x, y)) << "vertex " << v;
    bool atCorner = false;
    for (const auto & [i, j] : corners)
    {
      atCorner = atCorner || (std::abs(xs[i] - x) < 1e-9 && std::abs(ys[j] - y) < 1e-9);
    }
    EXPECT_TRUE(atCorner) << "vertex " << v << " (" << x << ", " << y << ")";
    EXPECT_GT(Valence(mesh, int(v)), 0) << "vertex " << v;
  }
  // Vertices distinct, directed edges at most once, every edge in one or two triangles.
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    EXPECT_EQ(FindVertex(mesh.Vertices, mesh.Vertices(v, 0), mesh.Vertices(v, 1)), int(v));
  }
  for (const auto & [edge, count] : DirectedEdgeCounts(mesh))
  {
    EXPECT_EQ(count, 1) << "directed edge " << edge.first << " -> " << edge.second;
  }
}

TEST(PlanarMesh, InsideGridDropsTheVerticesOfRejectedCells)
{
  // An L shape on a 4 x 4 grid of unit cells: the corner at (4, 4) lies inside but belongs to no kept cell.
  const auto inside = [](double x, double y) { return x <= 2.0 || y <= 2.0 || (x == 4.0 && y == 4.0); };
  const PlanarMesh mesh = TriangulateInsideGrid(4.0, 4.0, 1.0, inside, "L");
  EXPECT_EQ(mesh.Triangles.rows(), 2 * 12);
  EXPECT_EQ(mesh.Vertices.rows(), 25 - 4);
  EXPECT_EQ(FindVertex(mesh.Vertices, 4.0, 4.0), -1);
  EXPECT_EQ(FindVertex(mesh.Vertices, 3.0, 3.0), -1);
  EXPECT_NEAR(TotalArea(mesh), 12.0, 1e-12);
  ExpectCounterClockwise(mesh);
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    EXPECT_GT(Valence(mesh, int(v)), 0) << "vertex " << v;
  }
}

TEST(PlanarMesh, NothingInsideThrowsNamingTheContext)
{
  const std::string never = InputErrorMessage(
    []
    {
      TriangulateInsideGrid(
        4.0, 4.0, 1.0, [](double, double) { return false; }, "the empty shape");
    });
  EXPECT_TRUE(Contains(never, "the empty shape")) << never;
  // A disk too small to hold a whole cell.
  const std::string small = InputErrorMessage(
    []
    {
      TriangulateInsideGrid(
        4.0, 4.0, 1.0, [](double x, double y) { return std::hypot(x - 2.0, y - 2.0) <= 0.9; }, "tiny disk");
    });
  EXPECT_TRUE(Contains(small, "tiny disk")) << small;
}

TEST(PlanarMesh, BadSizesThrowInputError)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto all = [](double, double) { return true; };
  EXPECT_THROW(TriangulateRectangle(0.0, 1.0, 0.1), InputError);
  EXPECT_THROW(TriangulateRectangle(1.0, -1.0, 0.1), InputError);
  EXPECT_THROW(TriangulateRectangle(1.0, 1.0, 0.0), InputError);
  EXPECT_THROW(TriangulateRectangle(1.0, 1.0, -0.5), InputError);
  EXPECT_THROW(TriangulateRectangle(nan, 1.0, 0.1), InputError);
  EXPECT_THROW(TriangulateRectangle(1.0, 1.0, nan), InputError);
  EXPECT_THROW(TriangulateRectangle(inf, 1.0, 0.1), InputError);
  EXPECT_TRUE(
    Contains(InputErrorMessage([&] { TriangulateInsideGrid(1.0, 0.0, 0.1, all, "grid context"); }), "grid context"));
  EXPECT_THROW(TriangulateInsideGrid(1.0, 1.0, -1.0, all, "x"), InputError);
}

// ------------------------------------------------------------------------------------------------------------------
// InsertPoints, on the 4 x 4 rectangle with unit cells (diagonals from lower left to upper right)

constexpr double Side = 4.0;

PointMatrix<2>
Points(std::initializer_list<std::pair<double, double>> list)
{
  PointMatrix<2> points(Eigen::Index(list.size()), 2);
  Eigen::Index row = 0;
  for (const auto & [x, y] : list)
  {
    points.row(row++) << x, y;
  }
  return points;
}

// Inserts one point and checks the counts, the area, the orientation, conformity and the returned vertex.
void
CheckSingleInsertion(double x, double y, double snap, int addedVertices, int addedTriangles, int valence)
{
  SCOPED_TRACE("point (" + std::to_string(x) + ", " + std::to_string(y) + ")");
  PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
  const Eigen::Index vertices = mesh.Vertices.rows();
  const Eigen::Index triangles = mesh.Triangles.rows();
  const std::vector<int> result = InsertPoints(mesh, Points({ { x, y } }), snap, "test");
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(mesh.Vertices.rows(), vertices + addedVertices);
  EXPECT_EQ(mesh.Triangles.rows(), triangles + addedTriangles);
  ASSERT_GE(result[0], 0);
  ASSERT_LT(result[0], mesh.Vertices.rows());
  EXPECT_LE(std::hypot(mesh.Vertices(result[0], 0) - x, mesh.Vertices(result[0], 1) - y), snap);
  if (addedVertices > 0)
  {
    EXPECT_EQ(result[0], int(vertices));
    EXPECT_EQ(mesh.Vertices(result[0], 0), x);
    EXPECT_EQ(mesh.Vertices(result[0], 1), y);
  }
  EXPECT_EQ(Valence(mesh, result[0]), valence);
  EXPECT_NEAR(TotalArea(mesh), Side * Side, 1e-12);
  ExpectCounterClockwise(mesh);
  ExpectConformingRectangle(mesh, Side, Side);
}

TEST(InsertPoints, PointInsideATriangleSplitsItInThree)
{
  CheckSingleInsertion(0.7, 0.2, 1e-6, 1, 2, 3);   // below the diagonal of cell (0, 0)
  CheckSingleInsertion(2.25, 3.6, 1e-6, 1, 2, 3);  // above the diagonal of cell (2, 3)
  CheckSingleInsertion(3.01, 1.02, 1e-6, 1, 2, 3); // near a vertex but farther than snap
  CheckSingleInsertion(1.3, 2.9, 0.0, 1, 2, 3);    // no snapping at all
}

TEST(InsertPoints, PointOnAnInteriorEdgeSplitsBothNeighbours)
{
  CheckSingleInsertion(1.5, 1.5, 1e-6, 1, 2, 4);                   // a diagonal
  CheckSingleInsertion(2.0, 1.25, 1e-6, 1, 2, 4);                  // a vertical grid edge
  CheckSingleInsertion(0.5, 3.0, 1e-6, 1, 2, 4);                   // a horizontal grid edge
  CheckSingleInsertion(2.0 + 1.0 / 3.0, 1.0 / 3.0, 1e-6, 1, 2, 4); // a diagonal, not exactly representable
}

TEST(InsertPoints, PointOnABoundaryEdgeSplitsOneTriangle)
{
  CheckSingleInsertion(2.5, 0.0, 1e-6, 1, 1, 2);  // bottom
  CheckSingleInsertion(4.0, 1.75, 1e-6, 1, 1, 2); // right
  CheckSingleInsertion(0.2, 4.0, 1e-6, 1, 1, 2);  // top
  CheckSingleInsertion(0.0, 3.5, 1e-6, 1, 1, 2);  // left
}

TEST(InsertPoints, PointNearAVertexIsThatVertex)
{
  for (const auto & [x, y] : std::vector<std::pair<double, double>>{ { 2.0 + 1e-7, 3.0 - 1e-7 }, { 2.0, 3.0 } })
  {
    PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
    const PlanarMesh before = mesh;
    const int expected = FindVertex(mesh.Vertices, 2.0, 3.0);
    ASSERT_GE(expected, 0);
    const std::vector<int> result = InsertPoints(mesh, Points({ { x, y } }), 1e-6, "test");
    EXPECT_EQ(result, std::vector<int>{ expected });
    EXPECT_EQ(mesh.Vertices, before.Vertices);
    EXPECT_EQ(mesh.Triangles, before.Triangles);
  }
  // A corner of the domain, exactly, without snapping.
  PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
  const Eigen::Index triangles = mesh.Triangles.rows();
  const std::vector<int> result = InsertPoints(mesh, Points({ { 4.0, 0.0 } }), 0.0, "test");
  EXPECT_EQ(result, std::vector<int>{ FindVertex(mesh.Vertices, 4.0, 0.0) });
  EXPECT_EQ(mesh.Triangles.rows(), triangles);
}

TEST(InsertPoints, SeveralPointsInOneCall)
{
  PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
  const Eigen::Index vertices = mesh.Vertices.rows();
  const Eigen::Index triangles = mesh.Triangles.rows();
  // Inside a triangle; then on an edge that insertion created; on an interior grid edge; on a boundary edge; on a
  // vertex.
  const PointMatrix<2> points = Points({ { 0.7, 0.2 }, { 0.85, 0.1 }, { 3.0, 2.5 }, { 1.5, 4.0 }, { 1.0, 1.0 } });
  const std::vector<int> result = InsertPoints(mesh, points, 1e-6, "several");
  ASSERT_EQ(result.size(), 5u);
  // (0.85, 0.1) is the midpoint of (1, 0) and (0.7, 0.2): an interior edge after the first insertion.
  EXPECT_EQ(mesh.Vertices.rows(), vertices + 4);
  EXPECT_EQ(mesh.Triangles.rows(), triangles + 2 + 2 + 2 + 1);
  for (int p = 0; p < 5; ++p)
  {
    EXPECT_EQ(mesh.Vertices.row(result[std::size_t(p)]), points.row(p)) << "point " << p + 1;
  }
  EXPECT_EQ(std::set<int>(result.begin(), result.end()).size(), 5u);
  EXPECT_EQ(Valence(mesh, result[0]), 3); // each split neighbour keeps it in one half
  EXPECT_EQ(Valence(mesh, result[1]), 4);
  EXPECT_EQ(Valence(mesh, result[2]), 4);
  EXPECT_EQ(Valence(mesh, result[3]), 2);
  EXPECT_NEAR(TotalArea(mesh), Side * Side, 1e-12);
  ExpectCounterClockwise(mesh);
  ExpectConformingRectangle(mesh, Side, Side);
}

TEST(InsertPoints, BadPointsThrowInputError)
{
  {
    PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
    const std::string message = InputErrorMessage(
      [&] {
        InsertPoints(mesh, Points({ { 5.0, 2.0 } }), 1e-6, "targets");
      });
    EXPECT_TRUE(Contains(message, "targets")) << message;
    EXPECT_TRUE(Contains(message, "point 1")) << message;
    EXPECT_TRUE(Contains(message, "outside")) << message;
  }
  {
    PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
    const std::string message = InputErrorMessage(
      [&] {
        InsertPoints(mesh, Points({ { 1.5, 2.5 }, { -1e-3, 2.0 } }), 1e-6, "targets");
      });
    EXPECT_TRUE(Contains(message, "point 2")) << message;
    EXPECT_TRUE(Contains(message, "outside")) << message;
  }
  {
    PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
    const std::string message = InputErrorMessage(
      [&] {
        InsertPoints(mesh, Points({ { 2.0, 3.0 }, { 2.0 + 1e-8, 3.0 } }), 1e-6, "targets");
      });
    EXPECT_TRUE(Contains(message, "duplicate")) << message;
    EXPECT_TRUE(Contains(message, "targets")) << message;
  }
  {
    // The same new point twice: the second lands on the vertex the first created.
    PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
    const std::string message = InputErrorMessage(
      [&] {
        InsertPoints(mesh, Points({ { 0.7, 0.2 }, { 0.7, 0.2 } }), 1e-6, "targets");
      });
    EXPECT_TRUE(Contains(message, "duplicate")) << message;
  }
  {
    PlanarMesh mesh = TriangulateRectangle(Side, Side, 1.0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(InsertPoints(mesh, Points({ { nan, 1.0 } }), 1e-6, "targets"), InputError);
    EXPECT_THROW(InsertPoints(mesh, Points({ { 1.0, nan } }), 1e-6, "targets"), InputError);
    EXPECT_THROW(InsertPoints(mesh, Points({ { std::numeric_limits<double>::infinity(), 1.0 } }), 1e-6, "targets"),
                 InputError);
  }
}

} // namespace
