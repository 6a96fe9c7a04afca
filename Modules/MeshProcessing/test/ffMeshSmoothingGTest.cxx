#include "ffMeshSmoothing.h"
#include "ffInputError.h"
#include "ffSurfaceIO.h"

#include "ffTestingHelpers.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

namespace
{
using foldfree::ComputeTriangleQuality;
using foldfree::CurvatureFlowOptions;
using foldfree::CurvatureFlowSmoothing;
using foldfree::InputError;
using foldfree::MeanNormalMovement;
using foldfree::PointMatrix;
using foldfree::SignedVolume;
using foldfree::SmoothingResult;
using foldfree::TangentPlaneSmoothing;
using foldfree::TangentPlaneSmoothingOptions;
using foldfree::TriangleMatrix;
using foldfree::TriangleQuality;

/** The test's own vertex normals and mean incident edge lengths (written here, not taken from the library, so the
 * jitter does not depend on the code under test). */
void
LocalFrames(const PointMatrix<3> & vertices,
            const TriangleMatrix & triangles,
            std::vector<Eigen::Vector3d> & normals,
            std::vector<double> & edgeLength)
{
  const auto n = static_cast<size_t>(vertices.rows());
  normals.assign(n, Eigen::Vector3d::Zero());
  edgeLength.assign(n, 0.0);
  std::vector<int> edgeCount(n, 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d b = vertices.row(triangles(t, 1)).transpose();
    const Eigen::Vector3d c = vertices.row(triangles(t, 2)).transpose();
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k)
    {
      const int i = triangles(t, k);
      const int j = triangles(t, (k + 1) % 3);
      normals[static_cast<size_t>(i)] += cross;
      const double length = (vertices.row(i) - vertices.row(j)).norm();
      // Every edge is seen from both ends (twice on a closed mesh, which does not change the mean).
      edgeLength[static_cast<size_t>(i)] += length;
      edgeLength[static_cast<size_t>(j)] += length;
      ++edgeCount[static_cast<size_t>(i)];
      ++edgeCount[static_cast<size_t>(j)];
    }
  }
  for (size_t i = 0; i < n; ++i)
  {
    normals[i].normalize();
    edgeLength[i] /= std::max(edgeCount[i], 1);
  }
}

/** A fixed-seed random move of each selected vertex within its tangent plane, uniform in a disc of radius
 * `fraction` times its mean incident edge length. */
PointMatrix<3>
TangentialJitter(const PointMatrix<3> & vertices,
                 const TriangleMatrix & triangles,
                 double fraction,
                 const std::vector<bool> & movable,
                 unsigned int seed)
{
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> edgeLength;
  LocalFrames(vertices, triangles, normals, edgeLength);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  PointMatrix<3> jittered = vertices;
  for (Eigen::Index i = 0; i < vertices.rows(); ++i)
  {
    if (!movable[static_cast<size_t>(i)])
    {
      continue;
    }
    const Eigen::Vector3d normal = normals[static_cast<size_t>(i)];
    // Rejection sampling gives a uniform point of the unit disc in the tangent plane.
    Eigen::Vector3d offset;
    do
    {
      offset = Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
      offset -= offset.dot(normal) * normal;
    } while (!(offset.norm() <= 1.0));
    jittered.row(i) += (fraction * edgeLength[static_cast<size_t>(i)] * offset).transpose();
  }
  return jittered;
}

/** (cells + 1)^2 vertices in the plane z = 0, each square split along its diagonal: every triangle is right
 * isosceles, so the regular grid's minimum angle is 45 degrees. */
void
FlatGrid(int cells, PointMatrix<3> & vertices, TriangleMatrix & triangles)
{
  const int side = cells + 1;
  vertices.resize(side * side, 3);
  for (int y = 0; y < side; ++y)
  {
    for (int x = 0; x < side; ++x)
    {
      vertices.row(y * side + x) << x, y, 0.0;
    }
  }
  triangles.resize(2 * cells * cells, 3);
  int t = 0;
  for (int y = 0; y < cells; ++y)
  {
    for (int x = 0; x < cells; ++x)
    {
      const int a = y * side + x;
      triangles.row(t++) << a, a + 1, a + side + 1;
      triangles.row(t++) << a, a + side + 1, a + side;
    }
  }
}

/** Regular tetrahedron on alternate corners of the cube [-1, 1]^3, faces counter-clockwise seen from outside. Its
 * volume by hand: the cube (8) minus four corner tetrahedra of (1/6) 2 * 2 * 2 each, 8 - 16/3 = 8/3. */
void
RegularTetrahedron(PointMatrix<3> & vertices, TriangleMatrix & triangles)
{
  vertices.resize(4, 3);
  vertices << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  triangles.resize(4, 3);
  triangles << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
}

/** An octahedron subdivided `levels` times, its vertices pushed onto the unit sphere; outward triangles. */
void
UnitSphere(int levels, PointMatrix<3> & vertices, TriangleMatrix & triangles)
{
  std::vector<Eigen::Vector3d> points = { { 1, 0, 0 },  { -1, 0, 0 }, { 0, 1, 0 },
                                          { 0, -1, 0 }, { 0, 0, 1 },  { 0, 0, -1 } };
  std::vector<Eigen::Vector3i> faces = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 },
                                         { 2, 0, 5 }, { 1, 2, 5 }, { 3, 1, 5 }, { 0, 3, 5 } };
  for (int level = 0; level < levels; ++level)
  {
    std::map<std::pair<int, int>, int> midpoint;
    const auto middle = [&](int a, int b)
    {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto found = midpoint.find(key);
      if (found != midpoint.end())
      {
        return found->second;
      }
      points.push_back((points[static_cast<size_t>(a)] + points[static_cast<size_t>(b)]).normalized());
      return midpoint[key] = static_cast<int>(points.size()) - 1;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const Eigen::Vector3i & f : faces)
    {
      const int ab = middle(f(0), f(1));
      const int bc = middle(f(1), f(2));
      const int ca = middle(f(2), f(0));
      finer.push_back({ f(0), ab, ca });
      finer.push_back({ ab, f(1), bc });
      finer.push_back({ ca, bc, f(2) });
      finer.push_back({ ab, bc, ca });
    }
    faces = finer;
  }
  vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i)
  {
    vertices.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  }
  triangles.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t t = 0; t < faces.size(); ++t)
  {
    triangles.row(static_cast<Eigen::Index>(t)) = faces[t].transpose();
  }
}

} // namespace

TEST(MeshSmoothing, CurvatureFlowShrinksSphereRadially)
{
  // On a sphere of radius R the mean curvature normal is L v = -2 v / R^2, so one implicit step gives
  // v^1 = v^0 / (1 + 2 lambda dt / R^2): a check of the cotangent weights and the mixed-area normalization.
  PointMatrix<3> sphere;
  TriangleMatrix triangles;
  UnitSphere(4, sphere, triangles);
  CurvatureFlowOptions options;
  options.Steps = 1;
  options.RelativeTimeStep = 1.0;
  const SmoothingResult flow = CurvatureFlowSmoothing(sphere, triangles, options);
  double edgeSum = 0.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      edgeSum += (sphere.row(triangles(t, c)) - sphere.row(triangles(t, (c + 1) % 3))).norm();
    }
  }
  const double h = edgeSum / (3.0 * static_cast<double>(triangles.rows()));
  const double expectedShrink = 1.0 - 1.0 / (1.0 + 2.0 * h * h);
  const Eigen::VectorXd radius = flow.Vertices.rowwise().norm();
  const double meanShrink = 1.0 - radius.mean();
  std::cout << "sphere: shrink " << meanShrink << " expected " << expectedShrink << "\n";
  EXPECT_NEAR(meanShrink / expectedShrink, 1.0, 0.05);
  // The move is along the normal (radial): the tangential part is tiny next to it.
  double tangential = 0.0;
  for (Eigen::Index i = 0; i < sphere.rows(); ++i)
  {
    const Eigen::RowVector3d move = flow.Vertices.row(i) - sphere.row(i);
    tangential = std::max(tangential, (move - move.dot(sphere.row(i)) * sphere.row(i)).norm());
  }
  EXPECT_LT(tangential, 0.1 * expectedShrink);
  EXPECT_EQ(flow.Iterations, 1);
}

TEST(TriangleQuality, EquilateralTriangle)
{
  PointMatrix<3> vertices(3, 3);
  vertices << 0, 0, 0, 2, 0, 0, 1, std::sqrt(3.0), 0;
  TriangleMatrix triangles(1, 3);
  triangles << 0, 1, 2;
  const TriangleQuality quality = ComputeTriangleQuality(vertices, triangles);
  EXPECT_NEAR(quality.MinimumAngle, 60.0, 1e-12);
  EXPECT_NEAR(quality.MeanAspectRatio, 1.0, 1e-12);
  EXPECT_NEAR(quality.MaximumAspectRatio, 1.0, 1e-12);
  EXPECT_EQ(quality.ShareBelow15Degrees, 0.0);
}

TEST(TriangleQuality, RightIsoscelesAndSkinnyTriangle)
{
  // Legs 1, 1, hypotenuse sqrt 2: R = sqrt(2) / 2 (half the hypotenuse), r = (1 + 1 - sqrt 2) / 2, so
  // R / (2 r) = sqrt(2) / (2 (2 - sqrt 2)) = (1 + sqrt 2) / 2 = 1.2071...
  PointMatrix<3> vertices(6, 3);
  const double tan10 = std::tan(10.0 * 3.14159265358979323846 / 180.0);
  vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 5, 1, 0, 5, 0, tan10, 5;
  TriangleMatrix rightIsosceles(1, 3);
  rightIsosceles << 0, 1, 2;
  const TriangleQuality right = ComputeTriangleQuality(vertices, rightIsosceles);
  const double expected = (1.0 + std::sqrt(2.0)) / 2.0;
  EXPECT_NEAR(right.MinimumAngle, 45.0, 1e-12);
  EXPECT_NEAR(right.MeanAspectRatio, expected, 1e-12);
  EXPECT_NEAR(right.MaximumAspectRatio, expected, 1e-12);
  EXPECT_EQ(right.ShareBelow15Degrees, 0.0);

  // Add a right triangle with a 10-degree corner (legs 1 and tan 10): one of two triangles is below 15 degrees.
  TriangleMatrix both(2, 3);
  both << 0, 1, 2, 3, 4, 5;
  const TriangleQuality mixed = ComputeTriangleQuality(vertices, both);
  EXPECT_NEAR(mixed.MinimumAngle, 10.0, 1e-10);
  EXPECT_EQ(mixed.ShareBelow15Degrees, 0.5);
  // Legs 1, t and hypotenuse h = sqrt(1 + t^2): R = h / 2, r = (1 + t - h) / 2, aspect = h / (2 (1 + t - h)).
  const double h = std::sqrt(1.0 + tan10 * tan10);
  const double skinny = h / (2.0 * (1.0 + tan10 - h));
  EXPECT_NEAR(mixed.MaximumAspectRatio, skinny, 1e-10);
  EXPECT_NEAR(mixed.MeanAspectRatio, 0.5 * (expected + skinny), 1e-10);
}

TEST(TriangleQuality, RegularTetrahedronVolume)
{
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  RegularTetrahedron(vertices, triangles);
  EXPECT_NEAR(SignedVolume(vertices, triangles), 8.0 / 3.0, 1e-12);
  // Flipping every face flips the sign; translating a closed mesh does not change its volume.
  TriangleMatrix flipped = triangles;
  flipped.col(1).swap(flipped.col(2));
  EXPECT_NEAR(SignedVolume(vertices, flipped), -8.0 / 3.0, 1e-12);
  PointMatrix<3> moved = vertices;
  moved.rowwise() += Eigen::RowVector3d(10.0, -3.0, 7.0);
  EXPECT_NEAR(SignedVolume(moved, triangles), 8.0 / 3.0, 1e-11);
  // Edge 2 sqrt 2 throughout: four equilateral faces.
  const TriangleQuality quality = ComputeTriangleQuality(vertices, triangles);
  EXPECT_NEAR(quality.MinimumAngle, 60.0, 1e-12);
  EXPECT_NEAR(quality.MaximumAspectRatio, 1.0, 1e-12);
}

TEST(TriangleQuality, NormalMovementByHand)
{
  // Flat square in z = 0 (normals +z): moving one vertex by (0.3, 0, -0.4) is 0.4 along its normal; mean over 4.
  PointMatrix<3> vertices(4, 3);
  vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  TriangleMatrix triangles(2, 3);
  triangles << 0, 1, 2, 0, 2, 3;
  PointMatrix<3> moved = vertices;
  moved.row(2) += Eigen::RowVector3d(0.3, 0.0, -0.4);
  EXPECT_NEAR(MeanNormalMovement(vertices, moved, triangles), 0.1, 1e-15);
  EXPECT_THROW(MeanNormalMovement(vertices, moved.topRows(3), triangles), InputError);
}

TEST(MeshSmoothing, InvalidInputThrows)
{
  PointMatrix<3> vertices;
  TriangleMatrix triangles;
  FlatGrid(3, vertices, triangles);
  for (const double lambda : { 0.0, -0.1, 0.25, 0.3, 1.0, std::numeric_limits<double>::quiet_NaN() })
  {
    TangentPlaneSmoothingOptions options;
    options.StepLength = lambda;
    EXPECT_THROW(TangentPlaneSmoothing(vertices, triangles, options), InputError) << "lambda " << lambda;
  }
  TangentPlaneSmoothingOptions valid;
  valid.StepLength = 0.249;
  EXPECT_NO_THROW(TangentPlaneSmoothing(vertices, triangles, valid));

  for (const int bad : { -1, static_cast<int>(vertices.rows()) })
  {
    TriangleMatrix broken = triangles;
    broken(2, 1) = bad;
    EXPECT_THROW(TangentPlaneSmoothing(vertices, broken), InputError) << "index " << bad;
    EXPECT_THROW(CurvatureFlowSmoothing(vertices, broken), InputError) << "index " << bad;
    EXPECT_THROW(ComputeTriangleQuality(vertices, broken), InputError) << "index " << bad;
    EXPECT_THROW(SignedVolume(vertices, broken), InputError) << "index " << bad;
    EXPECT_THROW(MeanNormalMovement(vertices, vertices, broken), InputError) << "index " << bad;
  }
  TriangleMatrix repeated = triangles;
  repeated(0, 2) = repeated(0, 0);
  EXPECT_THROW(TangentPlaneSmoothing(vertices, repeated), InputError);
  EXPECT_THROW(TangentPlaneSmoothing(vertices, TriangleMatrix(0, 3)), InputError);

  CurvatureFlowOptions flow;
  flow.RelativeTimeStep = 0.0;
  EXPECT_THROW(CurvatureFlowSmoothing(vertices, triangles, flow), InputError);
  flow.RelativeTimeStep = 1.0;
  flow.StepLength = -1.0;
  EXPECT_THROW(CurvatureFlowSmoothing(vertices, triangles, flow), InputError);
}

TEST(MeshSmoothing, FlatGridStaysInPlaneAndBecomesRegular)
{
  constexpr int cells = 12;
  PointMatrix<3> grid;
  TriangleMatrix triangles;
  FlatGrid(cells, grid, triangles);
  std::vector<bool> interior(static_cast<size_t>(grid.rows()), false);
  for (Eigen::Index i = 0; i < grid.rows(); ++i)
  {
    const double x = grid(i, 0);
    const double y = grid(i, 1);
    interior[static_cast<size_t>(i)] = x > 0.0 && y > 0.0 && x < cells && y < cells;
  }
  const PointMatrix<3> jittered = TangentialJitter(grid, triangles, 0.3, interior, 7u);
  const TriangleQuality before = ComputeTriangleQuality(jittered, triangles);
  const double jitterDistance = (jittered - grid).rowwise().norm().maxCoeff();

  TangentPlaneSmoothingOptions options;
  options.Tolerance = 1e-10;
  options.MaximumIterations = 2000;
  const SmoothingResult smoothed = TangentPlaneSmoothing(jittered, triangles, options);
  const TriangleQuality after = ComputeTriangleQuality(smoothed.Vertices, triangles);
  const double remaining = (smoothed.Vertices - grid).rowwise().norm().maxCoeff();
  std::cout << "flat grid: min angle " << before.MinimumAngle << " -> " << after.MinimumAngle << ", share<15 "
            << before.ShareBelow15Degrees << " -> " << after.ShareBelow15Degrees << ", distance to regular grid "
            << jitterDistance << " -> " << remaining << ", sweeps " << smoothed.Iterations << "\n";

  // The move of Eq. 6.9 lies in the tangent plane, which for a flat 1-ring is the plane itself.
  EXPECT_LE(smoothed.Vertices.col(2).cwiseAbs().maxCoeff(), 1e-12);
  for (Eigen::Index i = 0; i < grid.rows(); ++i)
  {
    if (!interior[static_cast<size_t>(i)])
    {
      EXPECT_EQ(smoothed.Vertices.row(i), grid.row(i)) << "boundary vertex " << i << " moved";
    }
  }
  EXPECT_LT(smoothed.Iterations, options.MaximumIterations);
  EXPECT_GT(after.MinimumAngle, before.MinimumAngle);
  EXPECT_LE(after.MinimumAngle, 45.0 + 1e-9);
  EXPECT_GT(after.MinimumAngle, 44.0);
  EXPECT_LT(remaining, 1e-3 * jitterDistance);
}

TEST(MeshSmoothing, CGALHandTangentPlaneVersusCurvatureFlow)
{
  const std::string path = foldfree::testing::ExtractCGALMesh("hand.off", "MeshSmoothing.hand");
  if (path.empty())
  {
    GTEST_SKIP() << "Debian package libcgal-demo (data.tar.gz with hand.off) is not installed";
  }
  const foldfree::TriangleSurface hand = foldfree::ReadSurface(path);
  const TriangleMatrix triangles = hand.Triangles;
  const std::vector<bool> all(static_cast<size_t>(hand.Vertices.rows()), true);
  const PointMatrix<3> jittered = TangentialJitter(hand.Vertices, triangles, 0.3, all, 2024u);

  const TriangleQuality original = ComputeTriangleQuality(hand.Vertices, triangles);
  const TriangleQuality before = ComputeTriangleQuality(jittered, triangles);
  const double volume = SignedVolume(jittered, triangles);

  // 50 sweeps: the minimum angle peaks near there and then drifts (measured 1.5, 6.7, 1.4, 7.2 degrees after 10,
  // 50, 200, 1000 sweeps) as vertices keep sliding through the tangent planes of the curved fingers; the thesis warns
  // that "much iteration may still degrade" the result.
  TangentPlaneSmoothingOptions tangentOptions;
  tangentOptions.MaximumIterations = 50;
  const SmoothingResult tangent = TangentPlaneSmoothing(jittered, triangles, tangentOptions);
  const TriangleQuality tangentQuality = ComputeTriangleQuality(tangent.Vertices, triangles);
  const double tangentNormal = MeanNormalMovement(jittered, tangent.Vertices, triangles);
  const double tangentVolume = SignedVolume(tangent.Vertices, triangles) - volume;

  // One implicit step of dt = h^2. No (dt, steps) in {0.001, 0.01, 0.1, 1, 10} h^2 x {1, 3, 10, 30} improved the
  // quality (the cotangent flow has no tangential component, and the jitter's obtuse corners give negative cotangent
  // weights): a comparable quality gain does not exist, so the flow is compared at its usual one-step setting.
  CurvatureFlowOptions flowOptions;
  flowOptions.Steps = 1;
  const SmoothingResult flow = CurvatureFlowSmoothing(jittered, triangles, flowOptions);
  const TriangleQuality flowQuality = ComputeTriangleQuality(flow.Vertices, triangles);
  const double flowNormal = MeanNormalMovement(jittered, flow.Vertices, triangles);
  const double flowVolume = SignedVolume(flow.Vertices, triangles) - volume;

  std::cout << "hand: " << hand.Vertices.rows() << " vertices, volume " << volume << "\n"
            << "original: min angle " << original.MinimumAngle << ", share<15 " << original.ShareBelow15Degrees
            << ", mean aspect " << original.MeanAspectRatio << "\n"
            << "jittered: min angle " << before.MinimumAngle << ", share<15 " << before.ShareBelow15Degrees
            << ", mean aspect " << before.MeanAspectRatio << "\n"
            << "tangent (" << tangent.Iterations << " sweeps): min angle " << tangentQuality.MinimumAngle
            << ", share<15 " << tangentQuality.ShareBelow15Degrees << ", mean aspect " << tangentQuality.MeanAspectRatio
            << ", normal move " << tangentNormal << ", dV " << tangentVolume << "\n"
            << "flow (" << flow.Iterations << " steps): min angle " << flowQuality.MinimumAngle << ", share<15 "
            << flowQuality.ShareBelow15Degrees << ", mean aspect " << flowQuality.MeanAspectRatio << ", normal move "
            << flowNormal << ", dV " << flowVolume << "\n";

  // Measured (seed 2024, 1197 vertices, volume 0.2421): jittered min angle 1.29 deg, share < 15 deg 0.116;
  // tangent-plane (50 sweeps) 6.69 deg, 0.0063, normal movement 0.00467, dV -0.0013;
  // curvature flow (1 step) 1.00 deg, 0.133, normal movement 0.0169, dV -0.0299.
  EXPECT_GT(tangentQuality.MinimumAngle, 2.0 * before.MinimumAngle);
  EXPECT_LT(tangentQuality.ShareBelow15Degrees, 0.25 * before.ShareBelow15Degrees);
  EXPECT_LT(tangentQuality.ShareBelow15Degrees, flowQuality.ShareBelow15Degrees);
  // Ratios measured 0.28 (normal movement) and 0.043 (volume change).
  EXPECT_LT(tangentNormal, 0.5 * flowNormal);
  EXPECT_LT(std::abs(tangentVolume), 0.2 * std::abs(flowVolume));
  // The flow shrinks the closed hand (outward triangles, positive volume).
  EXPECT_GT(volume, 0.0);
  EXPECT_LT(flowVolume, 0.0);

  // The quality guard: the smallest angle never gets worse and no triangle turns more than 60 degrees (measured
  // 1.29 -> 2.64 degrees after 50 sweeps, less than without the guard).
  TangentPlaneSmoothingOptions guarded = tangentOptions;
  guarded.QualityGuard = true;
  const SmoothingResult safe = TangentPlaneSmoothing(jittered, triangles, guarded);
  const TriangleQuality safeQuality = ComputeTriangleQuality(safe.Vertices, triangles);
  std::cout << "tangent with the quality guard: min angle " << safeQuality.MinimumAngle << ", share<15 "
            << safeQuality.ShareBelow15Degrees << '\n';
  EXPECT_GE(safeQuality.MinimumAngle, before.MinimumAngle);
  EXPECT_LT(safeQuality.ShareBelow15Degrees, 0.5 * before.ShareBelow15Degrees);
  double smallestCosine = 1.0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const auto normal = [&](const PointMatrix<3> & v)
    {
      const Eigen::Vector3d a = v.row(triangles(t, 0)).transpose();
      return Eigen::Vector3d((v.row(triangles(t, 1)).transpose() - a).cross(v.row(triangles(t, 2)).transpose() - a))
        .normalized();
    };
    smallestCosine = std::min(smallestCosine, normal(jittered).dot(normal(safe.Vertices)));
  }
  EXPECT_GT(smallestCosine, 0.5 - 1e-12);
}
