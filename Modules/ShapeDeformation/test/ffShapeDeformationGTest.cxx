// The foldover-free constrained deformation of Sec. 5.2.1 against the local/global baselines of Fig. 5-2/5-3.
#include "ffFoldoverFreeShapeDeformation.h"
#include "ffPlanarConstraintFile.h"
#include "ffShapeTriangulation.h"
#include "ffTriangleMeshBackwardMap.h"

#include "ffDiskEmbedding.h"
#include "ffInputError.h"
#include "ffTestingHelpers.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <random>

namespace
{
using namespace foldfree;

// A k x k grid over [0, 1]^2 (two counter-clockwise triangles per cell), keeping the cells whose centre `inside`
// accepts; unused vertices are dropped.
void
MaskedGrid(int k,
           const std::function<bool(double, double)> & inside,
           PointMatrix<2> & vertices,
           TriangleMatrix & triangles)
{
  std::vector<int> index(std::size_t((k + 1) * (k + 1)), -1);
  std::vector<Eigen::RowVector3i> kept;
  for (int j = 0; j < k; ++j)
  {
    for (int i = 0; i < k; ++i)
    {
      if (!inside((i + 0.5) / k, (j + 0.5) / k))
      {
        continue;
      }
      const int a = j * (k + 1) + i;
      kept.emplace_back(a, a + 1, a + k + 2);
      kept.emplace_back(a, a + k + 2, a + k + 1);
    }
  }
  int used = 0;
  for (auto & t : kept)
  {
    for (int c = 0; c < 3; ++c)
    {
      int & slot = index[std::size_t(t[c])];
      if (slot < 0)
      {
        slot = used++;
      }
    }
  }
  vertices.resize(used, 2);
  for (int v = 0; v < (k + 1) * (k + 1); ++v)
  {
    if (index[std::size_t(v)] >= 0)
    {
      vertices.row(index[std::size_t(v)]) << double(v % (k + 1)) / k, double(v / (k + 1)) / k;
    }
  }
  triangles.resize(Eigen::Index(kept.size()), 3);
  for (std::size_t t = 0; t < kept.size(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      triangles(Eigen::Index(t), c) = index[std::size_t(kept[t][c])];
    }
  }
}

int
Nearest(const PointMatrix<2> & vertices, double x, double y)
{
  Eigen::Index best = 0;
  (vertices.rowwise() - Eigen::RowVector2d(x, y)).rowwise().squaredNorm().minCoeff(&best);
  return int(best);
}

// Every result: flip-free on the mesh it returns, the residual measured from the output, the input vertices first.
void
ExpectFoldoverFree(const ShapeDeformationResult & result,
                   const PointMatrix<2> & rest,
                   const std::vector<int> & constraints,
                   const PointMatrix<2> & targets,
                   double tolerance)
{
  EXPECT_TRUE(result.Converged) << result.StopReason;
  ASSERT_EQ(result.Positions.rows(), result.RestVertices.rows());
  EXPECT_EQ(result.RestVertices.topRows(rest.rows()), rest);
  EXPECT_GT(DoubleSignedAreas(result.Positions, result.Triangles).minCoeff(), 0.0);
  EXPECT_EQ(result.Distortion.FlippedTriangles, 0);
  double residual = 0.0;
  for (std::size_t k = 0; k < constraints.size(); ++k)
  {
    residual = std::max(residual, (result.Positions.row(constraints[k]) - targets.row(Eigen::Index(k))).norm());
  }
  EXPECT_LT(residual, tolerance);
  EXPECT_DOUBLE_EQ(result.Residual, residual);
}

// Fig. 5-3: a square mesh, its corners held, its centre pulled towards a corner. The local/global baselines with the
// constraints in the global step flip triangles; ours reaches the target without one.
TEST(FoldoverFreeShapeDeformation, SquareWithExtremeConstraintsOfFig5_3)
{
  PointMatrix<2> vertices;
  TriangleMatrix triangles;
  MaskedGrid(
    20, [](double, double) { return true; }, vertices, triangles);
  const std::vector<int> constraints{ Nearest(vertices, 0, 0),
                                      Nearest(vertices, 1, 0),
                                      Nearest(vertices, 1, 1),
                                      Nearest(vertices, 0, 1),
                                      Nearest(vertices, 0.5, 0.5) };
  for (const double t : { 0.85, 0.95 })
  {
    PointMatrix<2> targets(5, 2);
    targets << 0, 0, 1, 0, 1, 1, 0, 1, t, t;
    const auto arap =
      DeformLocalGlobalBaseline(vertices, triangles, constraints, targets, BaselineLocalStep::ClosestRotation);
    const auto karni =
      DeformLocalGlobalBaseline(vertices, triangles, constraints, targets, BaselineLocalStep::ClampedSingularValues);
    const auto ours = DeformShapeFoldoverFree(vertices, triangles, constraints, targets);
    std::cout << "square, centre to (" << t << ", " << t << "): ARAP flips " << arap.Distortion.FlippedTriangles
              << ", eigenvalue clamping flips " << karni.Distortion.FlippedTriangles << "; ours "
              << ours.LocalGlobalIterations << " local/global iterations (residual " << ours.LocalGlobalResidual
              << ") + " << ours.FinishingIterations << " RBF iterations, " << ours.AddedVertices
              << " Steiner vertices, residual " << ours.Residual << ", mean/max condition "
              << ours.Distortion.MeanConditionNumber << "/" << ours.Distortion.MaximumConditionNumber << "\n";
    SCOPED_TRACE("t = " + std::to_string(t));
    EXPECT_GT(arap.Distortion.FlippedTriangles, 0);
    EXPECT_GT(karni.Distortion.FlippedTriangles, 0);
    EXPECT_LT(arap.Residual, 1e-12) << "the baselines hold the constraints exactly";
    ExpectFoldoverFree(ours, vertices, constraints, targets, 1e-3);
    EXPECT_GT(ours.LocalGlobalIterations, 0u);
  }
}

// Fig. 5-2: an "m" (a bar over three legs), the outer legs' feet held and the middle leg's feet pushed up into or
// through the bar: the elbow collapse where the ARAP baseline flips.
TEST(FoldoverFreeShapeDeformation, ArchesOfFig5_2)
{
  const auto inside = [](double x, double y)
  {
    if (y > 0.65 && y < 0.85 && x > 0.1 && x < 0.9)
    {
      return true;
    }
    return y > 0.1 && y <= 0.65 && ((x > 0.1 && x < 0.25) || (x > 0.425 && x < 0.575) || (x > 0.75 && x < 0.9));
  };
  PointMatrix<2> vertices;
  TriangleMatrix triangles;
  MaskedGrid(40, inside, vertices, triangles);
  const std::vector<int> constraints{ Nearest(vertices, 0.1, 0.1),   Nearest(vertices, 0.25, 0.1),
                                      Nearest(vertices, 0.75, 0.1),  Nearest(vertices, 0.9, 0.1),
                                      Nearest(vertices, 0.425, 0.1), Nearest(vertices, 0.575, 0.1) };
  for (const double height : { 0.5, 0.95 })
  {
    PointMatrix<2> targets(6, 2);
    for (int k = 0; k < 4; ++k)
    {
      targets.row(k) = vertices.row(constraints[std::size_t(k)]);
    }
    targets.row(4) << 0.425, height;
    targets.row(5) << 0.575, height;
    const auto arap =
      DeformLocalGlobalBaseline(vertices, triangles, constraints, targets, BaselineLocalStep::ClosestRotation);
    const auto ours = DeformShapeFoldoverFree(vertices, triangles, constraints, targets);
    std::cout << "m, middle feet to height " << height << ": ARAP flips " << arap.Distortion.FlippedTriangles
              << "; ours " << ours.LocalGlobalIterations << " local/global iterations (residual "
              << ours.LocalGlobalResidual << ") + " << ours.FinishingIterations << " RBF iterations, residual "
              << ours.Residual << ", mean condition " << ours.Distortion.MeanConditionNumber << " (ARAP "
              << arap.Distortion.MeanConditionNumber << ")\n";
    SCOPED_TRACE("height " + std::to_string(height));
    EXPECT_GT(arap.Distortion.FlippedTriangles, 0);
    ExpectFoldoverFree(ours, vertices, constraints, targets, 1e-3);
  }
}

// Where the as-rigid-as-possible placement flips nothing it is the answer: a rigid motion of the constraints is met
// exactly with no distortion.
TEST(FoldoverFreeShapeDeformation, ARigidMotionOfTheConstraintsIsReproducedRigidly)
{
  PointMatrix<2> vertices;
  TriangleMatrix triangles;
  MaskedGrid(
    10, [](double, double) { return true; }, vertices, triangles);
  const std::vector<int> constraints{ Nearest(vertices, 0.2, 0.2),
                                      Nearest(vertices, 0.8, 0.3),
                                      Nearest(vertices, 0.5, 0.9) };
  Eigen::Matrix2d rotation;
  rotation << std::cos(0.6), -std::sin(0.6), std::sin(0.6), std::cos(0.6);
  PointMatrix<2> targets(3, 2);
  for (int k = 0; k < 3; ++k)
  {
    targets.row(k) =
      (rotation * vertices.row(constraints[std::size_t(k)]).transpose()).transpose() + Eigen::RowVector2d(0.3, -0.1);
  }
  const auto ours = DeformShapeFoldoverFree(vertices, triangles, constraints, targets);
  ExpectFoldoverFree(ours, vertices, constraints, targets, 1e-9);
  EXPECT_EQ(ours.FinishingIterations, 0u);
  EXPECT_LT(ours.Distortion.ARAPEnergy, 1e-10);
  EXPECT_NEAR(ours.Distortion.MaximumConditionNumber, 1.0, 1e-5);
}

// Hard random cases on a square: 3-8 constraints moved up to 0.3; every result is foldover-free.
TEST(FoldoverFreeShapeDeformation, RandomConstraintsNeverFlip)
{
  PointMatrix<2> vertices;
  TriangleMatrix triangles;
  MaskedGrid(
    16, [](double, double) { return true; }, vertices, triangles);
  int converged = 0, arapFolds = 0;
  for (int seed = 0; seed < 20; ++seed)
  {
    std::mt19937 random{ unsigned(seed) };
    std::uniform_int_distribution<int> count(3, 8);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<double> position(0.1, 0.9);
    const int n = count(random);
    std::vector<int> constraints;
    PointMatrix<2> targets(n, 2);
    while (int(constraints.size()) < n)
    {
      const int v = Nearest(vertices, position(random), position(random));
      if (std::find(constraints.begin(), constraints.end(), v) == constraints.end())
      {
        targets.row(Eigen::Index(constraints.size())) =
          vertices.row(v) + 0.3 * Eigen::RowVector2d(unit(random), unit(random));
        constraints.push_back(v);
      }
    }
    arapFolds +=
      DeformLocalGlobalBaseline(vertices, triangles, constraints, targets, BaselineLocalStep::ClosestRotation)
        .Distortion.FlippedTriangles > 0;
    const auto ours = DeformShapeFoldoverFree(vertices, triangles, constraints, targets);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_GT(DoubleSignedAreas(ours.Positions, ours.Triangles).minCoeff(), 0.0);
    converged += ours.Converged;
  }
  std::cout << "random: ARAP folds " << arapFolds << " of 20; ours converges on " << converged << ", no flip in any\n";
  EXPECT_GE(arapFolds, 5);
}

// Backward mapping: under an affine deformation every covered pixel maps back to the affine preimage exactly; pixels
// outside the deformed mesh get NaN; the coverage equals the pixels inside the deformed square.
TEST(BackwardMapPixels, AnAffineDeformationMapsBackToItsPreimage)
{
  PointMatrix<2> unit;
  TriangleMatrix triangles;
  MaskedGrid(
    8, [](double, double) { return true; }, unit, triangles);
  const PointMatrix<2> rest = 40.0 * unit; // a 40 x 40 pixel square
  Eigen::Matrix2d m;
  m << 1.2, 0.3, -0.2, 0.9;
  const Eigen::RowVector2d shift(7.3, 11.6);
  const PointMatrix<2> deformed = (rest * m.transpose()).rowwise() + shift;
  const int width = 90, height = 80;
  const PointMatrix<2> source = BackwardMapPixels(rest, deformed, triangles, width, height);
  ASSERT_EQ(source.rows(), width * height);
  const Eigen::Matrix2d inverse = m.inverse();
  int covered = 0, expected = 0;
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      const Eigen::Vector2d preimage = inverse * (Eigen::Vector2d(i, j) - shift.transpose());
      const bool inside = preimage.minCoeff() > 1e-9 && preimage.maxCoeff() < 40.0 - 1e-9;
      const bool outside = preimage.minCoeff() < -1e-9 || preimage.maxCoeff() > 40.0 + 1e-9;
      const Eigen::RowVector2d s = source.row(j * width + i);
      if (inside)
      {
        ++expected;
        ASSERT_TRUE(s.allFinite()) << "pixel " << i << ", " << j;
        EXPECT_NEAR((s.transpose() - preimage).norm(), 0.0, 1e-9);
      }
      if (outside)
      {
        EXPECT_FALSE(s.allFinite()) << "pixel " << i << ", " << j;
      }
      covered += s.allFinite();
    }
  }
  EXPECT_GE(covered, expected);
  EXPECT_GT(expected, 1500);
}

// After a real foldover-free deformation, every covered pixel's source lies in the rest square, and mapping it forward
// through the same triangles gives the pixel back.
TEST(BackwardMapPixels, RoundTripsThroughAFoldoverFreeDeformation)
{
  PointMatrix<2> unit;
  TriangleMatrix triangles;
  MaskedGrid(
    12, [](double, double) { return true; }, unit, triangles);
  const PointMatrix<2> rest = 60.0 * unit;
  const std::vector<int> constraints{
    Nearest(rest, 0, 0), Nearest(rest, 60, 0), Nearest(rest, 60, 60), Nearest(rest, 0, 60), Nearest(rest, 30, 30)
  };
  PointMatrix<2> targets(5, 2);
  targets << 0, 0, 60, 0, 60, 60, 0, 60, 48, 45;
  const auto deformation = DeformShapeFoldoverFree(rest, triangles, constraints, targets);
  ASSERT_TRUE(deformation.Converged);
  const PointMatrix<2> source =
    BackwardMapPixels(deformation.RestVertices, deformation.Positions, deformation.Triangles, 61, 61);
  // Forward through the rest triangle that contains the source (brute force), every 7th covered pixel.
  int covered = 0, checked = 0;
  for (Eigen::Index p = 0; p < source.rows(); ++p)
  {
    if (!source.row(p).allFinite())
    {
      continue;
    }
    ++covered;
    EXPECT_GE(source.row(p).minCoeff(), -1e-9);
    EXPECT_LE(source.row(p).maxCoeff(), 60.0 + 1e-9);
    if (covered % 7 != 0)
    {
      continue;
    }
    const Eigen::RowVector2d point = source.row(p);
    for (Eigen::Index t = 0; t < deformation.Triangles.rows(); ++t)
    {
      const auto corner = [&](const PointMatrix<2> & v, int c) -> Eigen::RowVector2d
      { return v.row(deformation.Triangles(t, c)); };
      const Eigen::RowVector2d a = corner(deformation.RestVertices, 0), b = corner(deformation.RestVertices, 1),
                               c = corner(deformation.RestVertices, 2);
      const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
      const double wa = ((b.x() - point.x()) * (c.y() - point.y()) - (c.x() - point.x()) * (b.y() - point.y())) / area;
      const double wb = ((c.x() - point.x()) * (a.y() - point.y()) - (a.x() - point.x()) * (c.y() - point.y())) / area;
      const double wc = 1.0 - wa - wb;
      if (wa >= -1e-9 && wb >= -1e-9 && wc >= -1e-9)
      {
        const Eigen::RowVector2d image = wa * corner(deformation.Positions, 0) + wb * corner(deformation.Positions, 1) +
                                         wc * corner(deformation.Positions, 2);
        // Exact inside a triangle; a pixel within 0.01 pixel of an edge may come from the neighbour's extension.
        EXPECT_NEAR(image.x(), double(p % 61), 0.02);
        EXPECT_NEAR(image.y(), double(p / 61), 0.02);
        ++checked;
        break;
      }
    }
  }
  EXPECT_GT(covered, 61 * 61 / 2) << "the boundary is free between the held corners, so it bows in";
  EXPECT_GT(checked, covered / 8);
}

TEST(BackwardMapPixels, RefusesMismatchedInput)
{
  PointMatrix<2> unit;
  TriangleMatrix triangles;
  MaskedGrid(
    2, [](double, double) { return true; }, unit, triangles);
  EXPECT_THROW(BackwardMapPixels(unit, unit.topRows(3), triangles, 4, 4), InputError);
  EXPECT_THROW(BackwardMapPixels(unit, unit, triangles, 0, 4), InputError);
}

// The constrained Delaunay triangulation of a square with a square hole: exact area (the outline is kept), no
// triangle in the hole, no edge longer than asked, no angle below CGAL's 20.7-degree bound (minus rounding), and the
// boundary made of the polygons' segments.
TEST(TriangulatePolygons, ASquareWithAHoleIsMeshedInsideOnly)
{
  PointMatrix<2> outer(4, 2), hole(4, 2);
  outer << 0, 0, 10, 0, 10, 10, 0, 10;
  hole << 3, 3, 3, 6, 6, 6, 6, 3; // clockwise: orientation does not matter
  const PlanarMesh mesh = TriangulatePolygons({ outer, hole }, 1.0, "square");
  const Eigen::VectorXd areas = DoubleSignedAreas(mesh.Vertices, mesh.Triangles);
  EXPECT_GT(areas.minCoeff(), 0.0);
  EXPECT_NEAR(0.5 * areas.sum(), 100.0 - 9.0, 1e-9);
  double smallest = M_PI, longest = 0.0;
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    Eigen::RowVector2d centroid = Eigen::RowVector2d::Zero();
    for (int c = 0; c < 3; ++c)
    {
      const Eigen::RowVector2d a = mesh.Vertices.row(mesh.Triangles(t, c));
      const Eigen::RowVector2d b = mesh.Vertices.row(mesh.Triangles(t, (c + 1) % 3));
      const Eigen::RowVector2d d = mesh.Vertices.row(mesh.Triangles(t, (c + 2) % 3));
      longest = std::max(longest, (b - a).norm());
      smallest = std::min(smallest, std::acos((b - a).normalized().dot((d - a).normalized())));
      centroid += a / 3.0;
    }
    EXPECT_FALSE(centroid.x() > 3 && centroid.x() < 6 && centroid.y() > 3 && centroid.y() < 6) << "triangle " << t;
  }
  EXPECT_LE(longest, 1.0 + 1e-9);
  EXPECT_GE(smallest * 180.0 / M_PI, 20.0);
  EXPECT_EQ(BoundaryLoops(mesh.Triangles, mesh.Vertices.rows(), "mesh").size(), 2u);
  EXPECT_THROW(TriangulatePolygons({ outer.topRows(2) }, 1.0, "line"), InputError);
  EXPECT_THROW(TriangulatePolygons({ outer }, 0.0, "size"), InputError);
}
} // namespace

// The constraints CSV of `deform2d`, as spreadsheets export it: a byte order mark, lines ended by CR alone.
TEST(PlanarConstraintFile, ReadsAByteOrderMarkAndCROnlyLinesAndNamesAFolder)
{
  const auto folder = foldfree::testing::TestOutputDirectory("PlanarConstraintFile.LineEnds");
  const std::string path = (folder / "c.csv").string();
  std::ofstream(path, std::ios::binary) << "\xEF\xBB\xBFx,y,target_x,target_y\r1,2,3,4\r# moved\r5,6,7,8.5\r";
  const foldfree::PlanarConstraints constraints = foldfree::ReadPlanarConstraints(path);
  ASSERT_EQ(constraints.Sources.rows(), 2);
  EXPECT_EQ(constraints.Sources.row(1), Eigen::RowVector2d(5, 6));
  EXPECT_EQ(constraints.Targets.row(1), Eigen::RowVector2d(7, 8.5));
  try
  {
    foldfree::ReadPlanarConstraints(folder.string());
    ADD_FAILURE() << "a folder was read";
  }
  catch (const foldfree::InputError & error)
  {
    EXPECT_NE(std::string(error.what()).find("is a folder, not a file"), std::string::npos) << error.what();
  }
}
