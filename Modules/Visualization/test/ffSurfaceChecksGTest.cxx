#include "ffSurfaceChecks.h"
#include "ffInputError.h"
#include "ffSurfaceIO.h"
#include "ffTrianglePairIntersection.h"

#include "ffSurfaceTestCases.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <set>
#include <utility>

namespace
{
using foldfree::CheckSurface;
using foldfree::SurfaceCheckReport;
using foldfree::TriangleSurface;
using foldfree::testing::Cube;
using foldfree::testing::Inverted;
using foldfree::testing::Merge;
using foldfree::testing::UVSphere;

/** Moeller-Trumbore, boundaries included: whether segment pq meets triangle abc. Written independently of the
 * library's separating-axis test; it ignores the coplanar case, which random and offset configurations avoid. */
bool
SegmentCrossesTriangle(const Eigen::Vector3d & p,
                       const Eigen::Vector3d & q,
                       const Eigen::Vector3d & a,
                       const Eigen::Vector3d & b,
                       const Eigen::Vector3d & c)
{
  const Eigen::Vector3d edge1 = b - a;
  const Eigen::Vector3d edge2 = c - a;
  const Eigen::Vector3d direction = q - p;
  const Eigen::Vector3d h = direction.cross(edge2);
  const double determinant = edge1.dot(h);
  if (std::abs(determinant) < 1e-14)
  {
    return false;
  }
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / determinant;
  if (u < 0.0 || u > 1.0)
  {
    return false;
  }
  const Eigen::Vector3d sCrossEdge1 = s.cross(edge1);
  const double v = direction.dot(sCrossEdge1) / determinant;
  if (v < 0.0 || u + v > 1.0)
  {
    return false;
  }
  const double t = edge2.dot(sCrossEdge1) / determinant;
  return t >= 0.0 && t <= 1.0;
}

/** Two triangles in general position intersect exactly when an edge of one crosses the other: the intersection is a
 * segment whose ends lie on edges. */
bool
IndependentTrianglesIntersect(const foldfree::detail::Triangle3 & a, const foldfree::detail::Triangle3 & b)
{
  for (int e = 0; e < 3; ++e)
  {
    if (SegmentCrossesTriangle(a[e], a[(e + 1) % 3], b[0], b[1], b[2]) ||
        SegmentCrossesTriangle(b[e], b[(e + 1) % 3], a[0], a[1], a[2]))
    {
      return true;
    }
  }
  return false;
}

bool
ShareVertex(const TriangleSurface & surface, Eigen::Index i, Eigen::Index j)
{
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      if (surface.Triangles(i, a) == surface.Triangles(j, b))
      {
        return true;
      }
    }
  }
  return false;
}

/** All O(T^2) pairs through the library's predicate: what the grid search must reproduce. */
Eigen::Index
BruteForceSelfIntersections(const TriangleSurface & surface)
{
  Eigen::AlignedBox3d bounds;
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    bounds.extend(surface.Vertices.row(v).transpose());
  }
  const double tolerance = foldfree::detail::IntersectionTolerance(bounds);
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < surface.Triangles.rows(); ++i)
  {
    for (Eigen::Index j = i + 1; j < surface.Triangles.rows(); ++j)
    {
      count += foldfree::detail::SurfaceTrianglesIntersect(surface, i, j, tolerance) ? 1 : 0;
    }
  }
  return count;
}

foldfree::detail::Triangle3
Triangle(const Eigen::Vector3d & a, const Eigen::Vector3d & b, const Eigen::Vector3d & c)
{
  return { a, b, c };
}

TriangleSurface
TwoTriangles(const foldfree::detail::Triangle3 & first,
             const Eigen::Matrix<int, 2, 3, Eigen::RowMajor> & corners,
             const std::vector<Eigen::Vector3d> & extra)
{
  TriangleSurface surface;
  surface.Vertices.resize(3 + static_cast<Eigen::Index>(extra.size()), 3);
  for (int c = 0; c < 3; ++c)
  {
    surface.Vertices.row(c) = first[static_cast<std::size_t>(c)].transpose();
  }
  for (std::size_t e = 0; e < extra.size(); ++e)
  {
    surface.Vertices.row(3 + static_cast<Eigen::Index>(e)) = extra[e].transpose();
  }
  surface.Triangles = corners;
  return surface;
}

} // namespace

TEST(CheckSurface, CubeIsClosedOrientedSphereWithExactVolume)
{
  // A closed genus-0 surface: V - E + F = 8 - 18 + 12 = 2.
  const TriangleSurface cube = Cube(2.0, Eigen::Vector3d(-3.0, 1.0, 5.0));
  const SurfaceCheckReport report = CheckSurface(cube);
  EXPECT_EQ(report.Vertices, 8);
  EXPECT_EQ(report.Triangles, 12);
  EXPECT_EQ(report.Edges, 18);
  EXPECT_EQ(report.BoundaryEdges, 0);
  EXPECT_EQ(report.NonManifoldEdges, 0);
  EXPECT_EQ(report.DegenerateTriangles, 0);
  EXPECT_EQ(report.Components, 1);
  EXPECT_EQ(report.EulerCharacteristic, 2);
  EXPECT_TRUE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  EXPECT_TRUE(report.SelfIntersectionExamples.empty());
  // Integer corners: every term of the divergence sum is exact.
  EXPECT_EQ(foldfree::SignedVolume(cube), 8.0);
}

TEST(CheckSurface, SelfIntersectionsAreOptional)
{
  EXPECT_EQ(CheckSurface(Cube(), false).SelfIntersectingPairs, -1);
}

TEST(CheckSurface, TorusHasEulerCharacteristicZero)
{
  const TriangleSurface torus = foldfree::testing::Torus(24, 12, 3.0, 1.0);
  const SurfaceCheckReport report = CheckSurface(torus);
  EXPECT_TRUE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(report.Components, 1);
  // Genus 1: 2 - 2g = 0; here V = 288, E = 864, F = 576.
  EXPECT_EQ(report.EulerCharacteristic, 0);
  EXPECT_EQ(report.Edges, 3 * 24 * 12);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  // The inscribed polyhedron encloses a little less than 2 pi^2 R r^2.
  const double exact = 2.0 * foldfree::testing::Pi * foldfree::testing::Pi * 3.0;
  EXPECT_GT(foldfree::SignedVolume(torus), 0.9 * exact);
  EXPECT_LT(foldfree::SignedVolume(torus), exact);
}

TEST(CheckSurface, TwoDisjointCubesAreTwoComponents)
{
  const TriangleSurface cubes = Merge(Cube(1.0), Cube(2.0, Eigen::Vector3d(5.0, 0.0, 0.0)));
  const SurfaceCheckReport report = CheckSurface(cubes);
  EXPECT_EQ(report.Components, 2);
  EXPECT_EQ(report.EulerCharacteristic, 4);
  EXPECT_TRUE(report.Closed);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  EXPECT_DOUBLE_EQ(foldfree::SignedVolume(cubes), 1.0 + 8.0);

  Eigen::VectorXi components;
  ASSERT_EQ(foldfree::TriangleComponents(cubes, components), 2);
  ASSERT_EQ(components.size(), 24);
  // Numbered by first triangle: the first cube's triangles come first.
  EXPECT_TRUE((components.head(12).array() == 0).all());
  EXPECT_TRUE((components.tail(12).array() == 1).all());
  const TriangleSurface second = foldfree::ExtractComponent(cubes, components, 1);
  EXPECT_EQ(second.Vertices.rows(), 8);
  EXPECT_EQ(second.Triangles.rows(), 12);
  EXPECT_DOUBLE_EQ(foldfree::SignedVolume(second), 8.0);
  EXPECT_EQ(second.Vertices.row(0), Eigen::RowVector3d(5.0, 0.0, 0.0));
  EXPECT_THROW(foldfree::ExtractComponent(cubes, components, 2), foldfree::InputError);
  EXPECT_THROW(foldfree::ExtractComponent(cubes, components.head(5), 0), foldfree::InputError);
}

TEST(CheckSurface, UnreferencedVerticesAreNotCounted)
{
  TriangleSurface cube = Cube();
  cube.Vertices.conservativeResize(9, 3);
  cube.Vertices.row(8) << 10, 10, 10;
  const SurfaceCheckReport report = CheckSurface(cube);
  EXPECT_EQ(report.Vertices, 9);
  EXPECT_EQ(report.EulerCharacteristic, 2);
  EXPECT_EQ(report.Components, 1);
}

TEST(CheckSurface, OpenBoxHasBoundaryLoop)
{
  // The cube without its top face (the triangles of z = 1): a disk, chi = 8 - 17 + 10 = 1, four boundary edges.
  const TriangleSurface cube = Cube();
  TriangleSurface open = cube;
  open.Triangles.resize(10, 3);
  open.Triangles << cube.Triangles.topRows(2), cube.Triangles.bottomRows(8);
  const SurfaceCheckReport report = CheckSurface(open);
  EXPECT_EQ(report.BoundaryEdges, 4);
  EXPECT_EQ(report.Edges, 17);
  EXPECT_EQ(report.EulerCharacteristic, 1);
  EXPECT_FALSE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
}

TEST(CheckSurface, ThreeTrianglesOnOneEdgeAreNonManifold)
{
  TriangleSurface fin;
  fin.Vertices.resize(5, 3);
  fin.Vertices << 0, 0, 0, 0, 0, 1, 1, 0, 0, -1, 0.2, 0, 0, -1, 0;
  fin.Triangles.resize(3, 3);
  fin.Triangles << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  const SurfaceCheckReport report = CheckSurface(fin);
  EXPECT_EQ(report.NonManifoldEdges, 1);
  // Each triangle's two other edges are its own.
  EXPECT_EQ(report.BoundaryEdges, 6);
  EXPECT_EQ(report.Edges, 7);
  EXPECT_FALSE(report.Closed);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
}

TEST(CheckSurface, InvertedCubeHasNegativeVolumeAndWindingNumber)
{
  const TriangleSurface inverted = Inverted(Cube(3.0));
  const SurfaceCheckReport report = CheckSurface(inverted);
  // Reversing every triangle keeps it consistent; only the sign shows it.
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(foldfree::SignedVolume(inverted), -27.0);
  EXPECT_NEAR(foldfree::WindingNumber(inverted, Eigen::Vector3d(1.0, 2.0, 0.5)), -1.0, 1e-12);
}

TEST(CheckSurface, OneFlippedTriangleIsInconsistent)
{
  TriangleSurface cube = Cube();
  std::swap(cube.Triangles(4, 1), cube.Triangles(4, 2));
  const SurfaceCheckReport report = CheckSurface(cube);
  EXPECT_TRUE(report.Closed);
  EXPECT_FALSE(report.ConsistentlyOriented);
}

TEST(CheckSurface, DegenerateTrianglesAreCounted)
{
  TriangleSurface cube = Cube();
  cube.Triangles.conservativeResize(14, 3);
  cube.Triangles.row(12) << 0, 0, 1; // repeated corner
  cube.Vertices.conservativeResize(9, 3);
  cube.Vertices.row(8) << 0.5, 0.0, 0.0; // on the edge 0-1
  cube.Triangles.row(13) << 0, 8, 1;     // three distinct, collinear corners
  EXPECT_EQ(CheckSurface(cube, false).DegenerateTriangles, 2);
}

TEST(CheckSurface, RefusesIndicesOutOfRangeAndNaN)
{
  TriangleSurface cube = Cube();
  cube.Triangles(3, 1) = 8;
  EXPECT_THROW(CheckSurface(cube), foldfree::InputError);
  cube = Cube();
  cube.Vertices(2, 0) = std::nan("");
  EXPECT_THROW(CheckSurface(cube), foldfree::InputError);
}

TEST(WindingNumber, OneInsideZeroOutside)
{
  const TriangleSurface cube = Cube(2.0, Eigen::Vector3d(-1.0, -1.0, -1.0));
  EXPECT_NEAR(foldfree::WindingNumber(cube, Eigen::Vector3d(0.1, -0.3, 0.7)), 1.0, 1e-12);
  EXPECT_NEAR(foldfree::WindingNumber(cube, Eigen::Vector3d(1.5, 0.0, 0.0)), 0.0, 1e-12);
  EXPECT_NEAR(foldfree::WindingNumber(cube, Eigen::Vector3d(30.0, -20.0, 10.0)), 0.0, 1e-12);
  const TriangleSurface sphere = UVSphere(12, 16, 2.0, Eigen::Vector3d(3.0, 0.0, 0.0));
  EXPECT_NEAR(foldfree::WindingNumber(sphere, Eigen::Vector3d(3.2, 0.1, -0.4)), 1.0, 1e-12);
  EXPECT_NEAR(foldfree::WindingNumber(sphere, Eigen::Vector3d(0.0, 0.0, 0.0)), 0.0, 1e-12);
  // Just outside and just inside a face: the generalized winding number jumps there, and nowhere else.
  EXPECT_NEAR(foldfree::WindingNumber(cube, Eigen::Vector3d(1.0 + 1e-6, 0.2, 0.3)), 0.0, 1e-5);
  EXPECT_NEAR(foldfree::WindingNumber(cube, Eigen::Vector3d(1.0 - 1e-6, 0.2, 0.3)), 1.0, 1e-5);
}

TEST(TrianglePairIntersection, AgreesWithEdgeCrossingTestOnRandomPairs)
{
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> coordinate(0.0, 1.0);
  const auto point = [&]()
  { return Eigen::Vector3d(coordinate(generator), coordinate(generator), coordinate(generator)); };
  int intersecting = 0;
  for (int pair = 0; pair < 20000; ++pair)
  {
    const auto a = Triangle(point(), point(), point());
    const auto b = Triangle(point(), point(), point());
    const bool expected = IndependentTrianglesIntersect(a, b);
    ASSERT_EQ(foldfree::detail::TrianglesIntersect(a, b, 1e-12), expected) << "pair " << pair;
    intersecting += expected ? 1 : 0;
  }
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(intersecting, 2000);
  EXPECT_LT(intersecting, 18000);
}

TEST(TrianglePairIntersection, CoplanarTriangles)
{
  const auto a = Triangle({ 0, 0, 0 }, { 2, 0, 0 }, { 0, 2, 0 });
  EXPECT_TRUE(foldfree::detail::TrianglesIntersect(a, Triangle({ 0.5, 0.5, 0 }, { 3, 0.5, 0 }, { 0.5, 3, 0 }), 1e-12));
  // Inside the other one entirely: no edges cross, the in-plane axes decide.
  EXPECT_TRUE(
    foldfree::detail::TrianglesIntersect(a, Triangle({ 0.2, 0.2, 0 }, { 0.6, 0.2, 0 }, { 0.2, 0.6, 0 }), 1e-12));
  EXPECT_FALSE(foldfree::detail::TrianglesIntersect(a, Triangle({ 1.5, 1.5, 0 }, { 3, 1.5, 0 }, { 1.5, 3, 0 }), 1e-12));
  // Parallel planes 1e-3 apart.
  EXPECT_FALSE(foldfree::detail::TrianglesIntersect(
    a, Triangle({ 0.2, 0.2, 1e-3 }, { 0.6, 0.2, 1e-3 }, { 0.2, 0.6, 1e-3 }), 1e-12));
}

TEST(TrianglePairIntersection, SharedCorner)
{
  const Eigen::Matrix<int, 2, 3, Eigen::RowMajor> fan =
    (Eigen::Matrix<int, 2, 3, Eigen::RowMajor>() << 0, 1, 2, 0, 3, 4).finished();
  const auto base = Triangle({ 0, 0, 0 }, { 2, 0, 0 }, { 0, 2, 0 });
  // The second triangle's far edge pierces the first one at (0.5, 0.5, 0).
  EXPECT_TRUE(foldfree::detail::SurfaceTrianglesIntersect(
    TwoTriangles(base, fan, { { 0.5, 0.5, -1 }, { 0.5, 0.5, 1 } }), 0, 1, 1e-12));
  // The reverse: the first triangle's far edge pierces the second, large one at (1, 1, 0).
  EXPECT_TRUE(
    foldfree::detail::SurfaceTrianglesIntersect(TwoTriangles(base, fan, { { 5, 5, -1 }, { 5, 5, 1 } }), 0, 1, 1e-12));
  // Around the corner like two faces of a cube: they meet only at the corner.
  EXPECT_FALSE(
    foldfree::detail::SurfaceTrianglesIntersect(TwoTriangles(base, fan, { { 0, 0, 2 }, { -2, 0, 0 } }), 0, 1, 1e-12));
  // Coplanar, overlapping wedges (folded fan) and coplanar wedges that only touch at the corner.
  EXPECT_TRUE(
    foldfree::detail::SurfaceTrianglesIntersect(TwoTriangles(base, fan, { { 1, 0.2, 0 }, { 1, 1, 0 } }), 0, 1, 1e-12));
  EXPECT_FALSE(
    foldfree::detail::SurfaceTrianglesIntersect(TwoTriangles(base, fan, { { -2, 0, 0 }, { 0, -2, 0 } }), 0, 1, 1e-12));
}

TEST(TrianglePairIntersection, SharedEdge)
{
  const Eigen::Matrix<int, 2, 3, Eigen::RowMajor> hinge =
    (Eigen::Matrix<int, 2, 3, Eigen::RowMajor>() << 0, 1, 2, 1, 0, 3).finished();
  const auto base = Triangle({ 0, 0, 0 }, { 2, 0, 0 }, { 0, 2, 0 });
  // Unfolded (opposite sides of the edge), folded flat onto each other, and folded almost flat but 1e-3 out of plane.
  EXPECT_FALSE(foldfree::detail::SurfaceTrianglesIntersect(TwoTriangles(base, hinge, { { 1, -1, 0 } }), 0, 1, 1e-12));
  EXPECT_TRUE(foldfree::detail::SurfaceTrianglesIntersect(TwoTriangles(base, hinge, { { 1, 1, 0 } }), 0, 1, 1e-12));
  EXPECT_FALSE(foldfree::detail::SurfaceTrianglesIntersect(TwoTriangles(base, hinge, { { 1, 1, 1e-3 } }), 0, 1, 1e-12));
  // A bent hinge meets only along the edge.
  EXPECT_FALSE(foldfree::detail::SurfaceTrianglesIntersect(TwoTriangles(base, hinge, { { 1, 1, 1 } }), 0, 1, 1e-12));
}

TEST(CheckSurface, InterpenetratingCubesCountMatchesIndependentPairTest)
{
  // Offsets chosen so that no edge runs through a vertex or a diagonal of the other cube.
  const TriangleSurface a = Cube(1.0);
  const TriangleSurface b = Cube(1.0, Eigen::Vector3d(0.27, 0.41, 0.63));
  const TriangleSurface both = Merge(a, b);
  Eigen::Index expected = 0;
  for (Eigen::Index i = 0; i < both.Triangles.rows(); ++i)
  {
    for (Eigen::Index j = i + 1; j < both.Triangles.rows(); ++j)
    {
      if (!ShareVertex(both, i, j) && IndependentTrianglesIntersect(foldfree::detail::TriangleCorners(both, i),
                                                                    foldfree::detail::TriangleCorners(both, j)))
      {
        ++expected;
      }
    }
  }
  // Each cube's faces meet inside its own surface only at shared edges and corners, so every pair is one of each.
  ASSERT_GT(expected, 0);
  const SurfaceCheckReport report = CheckSurface(both);
  EXPECT_EQ(report.SelfIntersectingPairs, expected);
  EXPECT_TRUE(report.Closed);
  EXPECT_EQ(report.Components, 2);
  ASSERT_FALSE(report.SelfIntersectionExamples.empty());
  for (const auto & [i, j] : report.SelfIntersectionExamples)
  {
    EXPECT_LT(i, 12);
    EXPECT_GE(j, 12);
  }
  EXPECT_EQ(foldfree::CountIntersectingTrianglePairs(a, b), expected);
}

TEST(CheckSurface, GridSearchMatchesBruteForceOnJitteredSphere)
{
  // Jitter of half the edge length crumples the sphere: many intersecting pairs, sharing a corner, or none.
  for (unsigned seed : { 1u, 2u, 3u })
  {
    const TriangleSurface crumpled = foldfree::testing::Jittered(UVSphere(12, 18), 0.15, seed);
    const Eigen::Index bruteForce = BruteForceSelfIntersections(crumpled);
    EXPECT_GT(bruteForce, 10) << "seed " << seed;
    EXPECT_EQ(CheckSurface(crumpled).SelfIntersectingPairs, bruteForce) << "seed " << seed;
  }
  // A triangle soup: nothing shared, boxes of all sizes.
  TriangleSurface soup;
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> coordinate(0.0, 10.0);
  std::uniform_real_distribution<double> offset(-1.0, 1.0);
  soup.Vertices.resize(900, 3);
  soup.Triangles.resize(300, 3);
  for (int t = 0; t < 300; ++t)
  {
    const Eigen::Vector3d centre(coordinate(generator), coordinate(generator), coordinate(generator));
    for (int c = 0; c < 3; ++c)
    {
      soup.Vertices.row(3 * t + c) =
        (centre + (t % 10 == 0 ? 4.0 : 1.0) * Eigen::Vector3d(offset(generator), offset(generator), offset(generator)))
          .transpose();
      soup.Triangles(t, c) = 3 * t + c;
    }
  }
  const Eigen::Index bruteForce = BruteForceSelfIntersections(soup);
  EXPECT_GT(bruteForce, 10);
  EXPECT_EQ(CheckSurface(soup).SelfIntersectingPairs, bruteForce);
}

TEST(CheckSurface, VertexPushedThroughTheOppositeSideIsFound)
{
  TriangleSurface sphere = UVSphere(16, 24, 5.0);
  ASSERT_EQ(CheckSurface(sphere).SelfIntersectingPairs, 0);
  // The north pole pushed down through the south cap: the topology does not change, only the geometry folds.
  sphere.Vertices.row(0) << 0.0, 0.0, -6.5;
  const SurfaceCheckReport report = CheckSurface(sphere);
  EXPECT_TRUE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(report.EulerCharacteristic, 2);
  EXPECT_GT(report.SelfIntersectingPairs, 0);
  EXPECT_EQ(report.SelfIntersectingPairs, BruteForceSelfIntersections(sphere));
  // Every intersecting pair involves the fan of the moved pole (triangles 0, 2, 4, ... of the caps loop).
  for (const auto & [i, j] : report.SelfIntersectionExamples)
  {
    const bool iOnPole = (sphere.Triangles.row(i).array() == 0).any();
    const bool jOnPole = (sphere.Triangles.row(j).array() == 0).any();
    EXPECT_TRUE(iOnPole || jOnPole) << i << " " << j;
  }
}

TEST(CheckSurface, LargeSurfaceIsCheckedThroughTheGrid)
{
  // 100,000 triangles, 5e9 pairs: the grid proposes only neighbours. The time is recorded, not asserted (it depends on
  // the build type and the machine; the brute-force comparisons above check that the grid misses nothing).
  const TriangleSurface sphere = UVSphere(200, 250, 30.0);
  ASSERT_EQ(sphere.Triangles.rows(), 2 * 250 * 199);
  const auto start = std::chrono::steady_clock::now();
  const SurfaceCheckReport report = CheckSurface(sphere);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("CheckSeconds", std::to_string(seconds));
  std::cout << "CheckSurface on " << report.Triangles << " triangles: " << seconds << " s\n";
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  EXPECT_TRUE(report.Closed);
  EXPECT_EQ(report.EulerCharacteristic, 2);
}

TEST(CountIntersectingTrianglePairs, ConcentricSpheresDoNotIntersect)
{
  const TriangleSurface inner = UVSphere(16, 24, 1.0);
  const TriangleSurface outer = UVSphere(20, 30, 2.0);
  EXPECT_EQ(foldfree::CountIntersectingTrianglePairs(inner, outer), 0);
  EXPECT_EQ(foldfree::CountIntersectingTrianglePairs(outer, inner), 0);
}

TEST(CountIntersectingTrianglePairs, OverlappingSpheresMatchBruteForce)
{
  const TriangleSurface a = UVSphere(16, 24, 1.0);
  const TriangleSurface b = UVSphere(14, 20, 1.0, Eigen::Vector3d(0.9, 0.31, 0.17));
  Eigen::Index expected = 0;
  for (Eigen::Index i = 0; i < a.Triangles.rows(); ++i)
  {
    for (Eigen::Index j = 0; j < b.Triangles.rows(); ++j)
    {
      expected +=
        IndependentTrianglesIntersect(foldfree::detail::TriangleCorners(a, i), foldfree::detail::TriangleCorners(b, j))
          ? 1
          : 0;
    }
  }
  EXPECT_GT(expected, 0);
  EXPECT_EQ(foldfree::CountIntersectingTrianglePairs(a, b), expected);
  EXPECT_EQ(foldfree::CountIntersectingTrianglePairs(b, a), expected);
}

namespace
{

/** V, E, F of an OFF triangle file counted here, independently of the library's reader and checks. */
struct OFFCounts
{
  long Vertices{ 0 };
  long Edges{ 0 };
  long Faces{ 0 };
};

OFFCounts
CountOFF(const std::string & path)
{
  std::ifstream file(path);
  std::string keyword;
  OFFCounts counts;
  long edgesInHeader = 0;
  file >> keyword >> counts.Vertices >> counts.Faces >> edgesInHeader;
  double coordinate = 0.0;
  for (long v = 0; v < 3 * counts.Vertices; ++v)
  {
    file >> coordinate;
  }
  std::set<std::pair<long, long>> edges;
  for (long f = 0; f < counts.Faces; ++f)
  {
    long corners = 0;
    long a = 0;
    long b = 0;
    long c = 0;
    file >> corners >> a >> b >> c;
    for (const auto & [from, to] : { std::pair{ a, b }, std::pair{ b, c }, std::pair{ c, a } })
    {
      edges.emplace(std::min(from, to), std::max(from, to));
    }
  }
  counts.Edges = static_cast<long>(edges.size());
  return file ? counts : OFFCounts{};
}

/** femur.off and hand.off from Debian libcgal-demo's data.tar.gz, extracted into the test's output folder. */
std::string
CGALMesh(const std::string & name)
{
  return foldfree::testing::ExtractCGALMesh(name, "CGALMeshes_" + name);
}

} // namespace

TEST(CheckSurface, CGALHandIsClosedSphere)
{
  const std::string path = CGALMesh("hand.off");
  if (path.empty())
  {
    GTEST_SKIP() << "Debian package libcgal-demo (data.tar.gz with hand.off) is not installed";
  }
  const TriangleSurface hand = foldfree::ReadSurface(path);
  const SurfaceCheckReport report = CheckSurface(hand);
  EXPECT_EQ(report.Vertices, 1197);
  EXPECT_EQ(report.Triangles, 2390);
  EXPECT_EQ(report.EulerCharacteristic, 2);
  EXPECT_TRUE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(report.Components, 1);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  const OFFCounts counts = CountOFF(path);
  EXPECT_EQ(report.Edges, counts.Edges);
  std::cout << "hand.off: V " << report.Vertices << ", E " << report.Edges << ", T " << report.Triangles << ", chi "
            << report.EulerCharacteristic << ", volume " << foldfree::SignedVolume(hand) << "\n";
}

TEST(CheckSurface, CGALFemurIsClosedWithoutSelfIntersections)
{
  const std::string path = CGALMesh("femur.off");
  if (path.empty())
  {
    GTEST_SKIP() << "Debian package libcgal-demo (data.tar.gz with femur.off) is not installed";
  }
  const TriangleSurface femur = foldfree::ReadSurface(path);
  const OFFCounts counts = CountOFF(path);
  ASSERT_GT(counts.Faces, 0);
  const auto start = std::chrono::steady_clock::now();
  const SurfaceCheckReport report = CheckSurface(femur);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(report.Vertices, counts.Vertices);
  EXPECT_EQ(report.Triangles, counts.Faces);
  EXPECT_EQ(report.Edges, counts.Edges);
  EXPECT_EQ(report.EulerCharacteristic, counts.Vertices - counts.Edges + counts.Faces);
  EXPECT_TRUE(report.Closed);
  EXPECT_TRUE(report.ConsistentlyOriented);
  EXPECT_EQ(report.Components, 1);
  EXPECT_EQ(report.SelfIntersectingPairs, 0);
  EXPECT_GT(foldfree::SignedVolume(femur), 0.0);
  RecordProperty("CheckSeconds", std::to_string(seconds));
  std::cout << "femur.off: V " << report.Vertices << ", E " << report.Edges << ", T " << report.Triangles << ", chi "
            << report.EulerCharacteristic << "; CheckSurface " << seconds << " s\n";
}
