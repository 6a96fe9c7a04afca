#include "ffTetrahedralMeshDeformation.h"

#include "ffSurfaceChecks.h"
#include "ffSurfaceIO.h"
#include "ffTetMeshTestHelpers.h"
#include "ffTetMeshTestSurfaces.h"
#include "ffTetrahedralize.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using namespace foldfree;
using namespace foldfree::testing;

constexpr double Pi = 3.14159265358979323846;

double
SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The corner tetrahedron a = 0, b = e_x, c = e_y, d = e_z (six times its volume is 1).
CellMatrix<4>
OneTetrahedron()
{
  CellMatrix<4> tetrahedra(1, 4);
  tetrahedra << 0, 1, 2, 3;
  return tetrahedra;
}

PointMatrix<3>
CornerPositions()
{
  PointMatrix<3> positions(4, 3);
  positions << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  return positions;
}

// Largest distance of the map's image of each source landmark from its target.
double
LandmarkResidual(const CompositeMap<3> & map, const PointMatrix<3> & source, const PointMatrix<3> & target)
{
  return (map.TransformPoints(source) - target).rowwise().norm().maxCoeff();
}

// Intersecting pairs between the deformed inner and outer walls of a tetrahedralized tube.
Eigen::Index
WallCrossings(const TriangleSurface & boundary, const Eigen::VectorXi & walls, const PointMatrix<3> & positions)
{
  TriangleSurface deformed = boundary;
  deformed.Vertices = positions;
  return CountIntersectingTrianglePairs(SelectTriangles(deformed, walls, int(TubeWall::Inner)),
                                        SelectTriangles(deformed, walls, int(TubeWall::Outer)));
}
} // namespace

// ---------------------------------------------------------------------------------------------------------------
// The per-tetrahedron step limiter on one tetrahedron, against volume polynomials computed by hand.

TEST(TetrahedronInversionStepLimiter, HalvesOnceWhenTheFullStepInverts)
{
  const CellMatrix<4> tetrahedra = OneTetrahedron();
  const PointMatrix<3> positions = CornerPositions();
  // Only d moves, by (0, 0, -1.5): 6 V(delta) = 1 - 1.5 delta, negative at 1 (-0.5), positive at 0.5 (0.25).
  PointMatrix<3> displacements = PointMatrix<3>::Zero(4, 3);
  displacements(3, 2) = -1.5;
  TetrahedronInversionStepLimiter limiter(tetrahedra);
  EXPECT_DOUBLE_EQ(limiter(1.0, positions, displacements), 0.5);
  EXPECT_EQ(limiter.Steps, 1u);
  EXPECT_EQ(limiter.LimitedSteps, 1u);
  EXPECT_EQ(limiter.Halvings, 1u);
}

TEST(TetrahedronInversionStepLimiter, HandlesTheCubicVolumePolynomial)
{
  const CellMatrix<4> tetrahedra = OneTetrahedron();
  const PointMatrix<3> positions = CornerPositions();
  // b, c and d each move towards a by 1.2 along their own axis: 6 V(delta) = (1 - 1.2 delta)^3, a cubic with its
  // root at delta = 1/1.2 = 0.8333: negative at 1 and at 0.9, positive at 0.5 and 0.45.
  PointMatrix<3> displacements = PointMatrix<3>::Zero(4, 3);
  displacements(1, 0) = -1.2;
  displacements(2, 1) = -1.2;
  displacements(3, 2) = -1.2;
  TetrahedronInversionStepLimiter limiter(tetrahedra);
  EXPECT_DOUBLE_EQ(limiter(1.0, positions, displacements), 0.5);
  EXPECT_DOUBLE_EQ(limiter(0.9, positions, displacements), 0.45);
  // 0.8 is below the root: (1 - 0.96)^3 > 0, taken as proposed.
  EXPECT_DOUBLE_EQ(limiter(0.8, positions, displacements), 0.8);
  EXPECT_EQ(limiter.Steps, 3u);
  EXPECT_EQ(limiter.LimitedSteps, 2u);
  EXPECT_EQ(limiter.Halvings, 2u);
}

TEST(TetrahedronInversionStepLimiter, HalvesRepeatedlyAndTreatsZeroVolumeAsInverted)
{
  const CellMatrix<4> tetrahedra = OneTetrahedron();
  const PointMatrix<3> positions = CornerPositions();
  PointMatrix<3> displacements = PointMatrix<3>::Zero(4, 3);
  // 6 V = 1 - 3.5 delta: root 0.2857; 1 and 0.5 invert, 0.25 does not.
  displacements(3, 2) = -3.5;
  TetrahedronInversionStepLimiter limiter(tetrahedra);
  EXPECT_DOUBLE_EQ(limiter(1.0, positions, displacements), 0.25);
  EXPECT_EQ(limiter.Halvings, 2u);
  // 6 V = 1 - 2 delta: exactly flat at 0.5, which is not accepted.
  displacements(3, 2) = -2.0;
  EXPECT_DOUBLE_EQ(limiter(1.0, positions, displacements), 0.25);
  EXPECT_EQ(limiter.Halvings, 4u);
  EXPECT_EQ(limiter.LimitedSteps, 2u);
}

TEST(TetrahedronInversionStepLimiter, LeavesStepsThatInvertNothing)
{
  const CellMatrix<4> tetrahedra = OneTetrahedron();
  const PointMatrix<3> positions = CornerPositions();
  // A translation and a stretch of d along z: 6 V = 1 + 0.7 delta > 0 for every delta >= 0.
  PointMatrix<3> displacements = PointMatrix<3>::Constant(4, 3, 2.5);
  displacements(3, 2) += 0.7;
  TetrahedronInversionStepLimiter limiter(tetrahedra);
  EXPECT_DOUBLE_EQ(limiter(1.0, positions, displacements), 1.0);
  EXPECT_DOUBLE_EQ(limiter(0.3, positions, displacements), 0.3);
  EXPECT_EQ(limiter.Steps, 2u);
  EXPECT_EQ(limiter.LimitedSteps, 0u);
  EXPECT_EQ(limiter.Halvings, 0u);
}

TEST(TetrahedronInversionStepLimiter, StopsAtTheMaximumNumberOfHalvings)
{
  const CellMatrix<4> tetrahedra = OneTetrahedron();
  const PointMatrix<3> positions = CornerPositions();
  PointMatrix<3> displacements = PointMatrix<3>::Zero(4, 3);
  displacements(3, 2) = -3.5; // needs two halvings
  TetrahedronInversionStepLimiter limiter(tetrahedra, 1);
  EXPECT_DOUBLE_EQ(limiter(1.0, positions, displacements), 0.5);
  EXPECT_EQ(limiter.Halvings, 1u);
}

// ---------------------------------------------------------------------------------------------------------------
// THE TUBE of thesis Fig. 4-1: a thick tube whose inner wall is pushed out beyond its outer wall at mid-length.
// A one-shot RBF is meant to drag the inner wall through the outer one; the foldover-free iteration must push the
// outer wall ahead of it.

namespace
{
constexpr double TubeInnerRadius = 10.0;
constexpr double TubeOuterRadius = 13.0;
constexpr double TubeLength = 60.0;
constexpr int TubeAround = 24;
constexpr int TubeAlong = 12;
// Radial push of the inner-wall ring: two wall thicknesses, i.e. to radius 16, 3 beyond the outer wall.
constexpr double TubePush = 2.0 * (TubeOuterRadius - TubeInnerRadius);

/** Which landmarks: `RingStep` picks every RingStep-th inner-wall vertex of the mid-length ring (12 of 24) to
 * push; every `FixedStep`-th vertex of the four end rings (inner and outer, z = 0 and z = L) is held; optionally
 * the outer-wall vertices of the bands `HeldOuterBands` at the pushed angles are held too. */
struct TubeSetup
{
  double Push{ TubePush };
  int RingStep{ 2 };
  int FixedStep{ 3 };
  std::vector<int> HeldOuterBands{};
  /** TetGen -a; 0: only the default quality refinement. */
  double MaximumVolume{ 0.0 };
};

struct TubeCase
{
  TriangleSurface Surface;
  TetrahedralMesh Mesh;
  TriangleSurface Boundary;
  Eigen::VectorXi Walls;
  PointMatrix<3> Source;
  PointMatrix<3> Target;
  Eigen::Index Pushed{ 0 };
  double Tolerance{ 0.0 };
  double TetGenSeconds{ 0.0 };
};

std::unique_ptr<TubeCase>
MakeTubeCase(const TubeSetup & setup)
{
  auto tube = std::make_unique<TubeCase>();
  tube->Surface = MakeTube(TubeInnerRadius, TubeOuterRadius, TubeLength, TubeAround, TubeAlong);
  TetrahedralizationOptions meshing;
  meshing.MaximumVolume = setup.MaximumVolume;
  TetrahedralizationReport report;
  tube->Mesh = Tetrahedralize({ tube->Surface }, meshing, "tube", &report);
  tube->TetGenSeconds = report.Seconds;
  tube->Boundary = RegionBoundarySurface(tube->Mesh);
  tube->Walls = ClassifyTubeWalls(tube->Boundary);
  tube->Tolerance = 1e-3 * MeanEdgeLength(tube->Mesh);

  // Vertex numbering of MakeTube: outer (i, j) = i around + j, inner (i, j) = (along + 1) around + i around + j.
  // TetGen keeps the input points, so these are mesh vertices.
  auto outer = [](int i, int j) { return i * TubeAround + j; };
  auto inner = [](int i, int j) { return (TubeAlong + 1) * TubeAround + i * TubeAround + j; };
  std::vector<Eigen::RowVector3d> source;
  std::vector<Eigen::RowVector3d> target;
  auto hold = [&](int v)
  {
    source.push_back(tube->Surface.Vertices.row(v));
    target.push_back(tube->Surface.Vertices.row(v));
  };
  for (int j = 0; j < TubeAround; j += setup.RingStep)
  {
    const Eigen::RowVector3d p = tube->Surface.Vertices.row(inner(TubeAlong / 2, j));
    const Eigen::RowVector3d radial(p.x() / TubeInnerRadius, p.y() / TubeInnerRadius, 0.0);
    source.push_back(p);
    target.push_back(p + setup.Push * radial);
  }
  tube->Pushed = static_cast<Eigen::Index>(source.size());
  for (int i : setup.HeldOuterBands)
  {
    for (int j = 0; j < TubeAround; j += setup.RingStep)
    {
      hold(outer(i, j));
    }
  }
  for (int i : { 0, TubeAlong })
  {
    for (int j = 0; j < TubeAround; j += setup.FixedStep)
    {
      hold(inner(i, j));
      hold(outer(i, j));
    }
  }
  tube->Source.resize(static_cast<Eigen::Index>(source.size()), 3);
  tube->Target.resize(static_cast<Eigen::Index>(source.size()), 3);
  for (std::size_t k = 0; k < source.size(); ++k)
  {
    tube->Source.row(static_cast<Eigen::Index>(k)) = source[k];
    tube->Target.row(static_cast<Eigen::Index>(k)) = target[k];
  }
  return tube;
}

// The one-shot RBF (biharmonic, as ITK's 3-D TPS, and the thesis' r^2 log r) inverts tetrahedra and drags the inner
// wall through the outer one.
void
ExpectOneShotFoldsTheTube(const TubeCase & tube, const std::string & label)
{
  for (KernelType type : { KernelType::Biharmonic, KernelType::ThinPlateSpline })
  {
    RadialKernel kernel;
    kernel.Type = type;
    const OneShotMeshDeformation oneShot = DeformTetrahedralMeshOneShot(tube.Mesh, tube.Source, tube.Target, kernel);
    const Eigen::Index crossings = WallCrossings(tube.Boundary, tube.Walls, oneShot.Positions);
    // Independent recount of the inverted tetrahedra.
    const Eigen::VectorXd ratios = SignedVolumes(oneShot.Positions, tube.Mesh.Tetrahedra)
                                     .cwiseQuotient(SignedVolumes(tube.Mesh.Vertices, tube.Mesh.Tetrahedra));
    EXPECT_EQ((ratios.array() <= 0.0).count(), oneShot.InvertedTetrahedra) << kernel.Describe();
    EXPECT_DOUBLE_EQ(ratios.minCoeff(), oneShot.MinimumVolumeRatio) << kernel.Describe();
    EXPECT_GT(oneShot.InvertedTetrahedra, 0)
      << label << ", one-shot " << kernel.Describe() << ": minimum volume ratio " << oneShot.MinimumVolumeRatio;
    EXPECT_GT(crossings, 0) << label << ", one-shot " << kernel.Describe();
    // The one-shot map interpolates the landmarks.
    EXPECT_LT(oneShot.LandmarkResidual, 1e-8 * TubeLength) << kernel.Describe();
    std::cout << label << ", one-shot " << kernel.Describe() << ": " << oneShot.InvertedTetrahedra << " of "
              << tube.Mesh.Tetrahedra.rows() << " tetrahedra inverted, volume ratio " << oneShot.MinimumVolumeRatio
              << " .. " << ratios.maxCoeff() << ", " << crossings << " intersecting inner/outer wall triangle pairs"
              << std::endl;
  }
}

// The foldover-free deformation reaches the targets, inverts nothing and keeps the walls apart.
void
ExpectFoldoverFreeTube(const TubeCase & tube, const std::string & label, bool expectConverged = true)
{
  FoldoverFreeDeformationOptions options;
  options.Tolerance = tube.Tolerance;
  // tetwarp's default: r^2 log r is C1 at its centres, where the biharmonic r has a cusp that the tetrahedra around a
  // landmark cannot follow linearly (the blown segment stalls with it on the default mesh).
  options.Kernel.Type = KernelType::ThinPlateSpline;
  const auto start = std::chrono::steady_clock::now();
  const TetrahedralMeshDeformationResult result = DeformTetrahedralMesh(tube.Mesh, tube.Source, tube.Target, options);
  const double seconds = SecondsSince(start);
  const DeformationResult<3> & deformation = result.Deformation;
  EXPECT_TRUE(deformation.Converged || !expectConverged)
    << label << ": " << deformation.StopReason << " after " << deformation.Iterations.size() << " iterations, residual "
    << deformation.Residual << ", " << result.Halvings << " halvings";
  EXPECT_EQ(result.InvertedTetrahedra, 0) << label;

  // Volume ratios recomputed here.
  const Eigen::VectorXd before = SignedVolumes(tube.Mesh.Vertices, tube.Mesh.Tetrahedra);
  const Eigen::VectorXd after = SignedVolumes(deformation.Positions, tube.Mesh.Tetrahedra);
  const Eigen::VectorXd ratios = after.cwiseQuotient(before);
  EXPECT_GT(ratios.minCoeff(), 0.0) << label;
  EXPECT_EQ(result.VolumeRatios.size(), ratios.size());
  if (result.VolumeRatios.size() == ratios.size())
  {
    EXPECT_LE((result.VolumeRatios - ratios).cwiseAbs().maxCoeff(), 1e-12 * ratios.cwiseAbs().maxCoeff());
  }
  EXPECT_DOUBLE_EQ(result.MinimumVolumeRatio, ratios.minCoeff());
  EXPECT_DOUBLE_EQ(result.MaximumVolumeRatio, ratios.maxCoeff());
  EXPECT_GT(result.CentroidJacobianDeterminants.minCoeff(), 0.0) << label;

  // Hard constraints reached: the composite map takes every source landmark to its target.
  const double residual = LandmarkResidual(deformation.Map, tube.Source, tube.Target);
  EXPECT_EQ(residual < tube.Tolerance, deformation.Converged) << label << ": residual " << residual;

  // The walls do not cross, the boundary does not intersect itself, and the outer wall went beyond the pushed
  // inner wall.
  const Eigen::Index crossings = WallCrossings(tube.Boundary, tube.Walls, deformation.Positions);
  EXPECT_EQ(crossings, 0) << label;
  const TriangleSurface deformedBoundary =
    RegionBoundarySurface(TetrahedralMesh{ deformation.Positions, tube.Mesh.Tetrahedra, tube.Mesh.Regions });
  const SurfaceCheckReport check = CheckSurface(deformedBoundary, true);
  EXPECT_TRUE(check.Closed);
  EXPECT_EQ(check.SelfIntersectingPairs, 0) << label;
  EXPECT_EQ(check.EulerCharacteristic, 0);
  double outerRadius = 0.0;
  for (Eigen::Index t = 0; t < tube.Boundary.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3 && tube.Walls(t) == int(TubeWall::Outer); ++c)
    {
      outerRadius = std::max(outerRadius, deformation.Positions.row(tube.Boundary.Triangles(t, c)).head<2>().norm());
    }
  }
  if (deformation.Converged)
  {
    EXPECT_GT(outerRadius, TubeInnerRadius + TubePush) << label;
  }

  ::testing::Test::RecordProperty("Iterations", std::to_string(deformation.Iterations.size()));
  ::testing::Test::RecordProperty("MinimumVolumeRatio", std::to_string(result.MinimumVolumeRatio));
  ::testing::Test::RecordProperty("Halvings", std::to_string(result.Halvings));
  ::testing::Test::RecordProperty("Seconds", std::to_string(seconds));
  std::cout << label << ", foldover-free: " << deformation.Iterations.size() << " iterations, converged "
            << deformation.Converged << " (" << deformation.StopReason << "), residual " << residual << " (tolerance "
            << tube.Tolerance << "), inverted " << result.InvertedTetrahedra << ", volume ratio "
            << result.MinimumVolumeRatio << " .. " << result.MaximumVolumeRatio << ", " << result.LimitedSteps
            << " limited steps / " << result.Halvings << " halvings, rerouted " << deformation.ReroutedPairs
            << ", wall crossings " << crossings << ", outer wall to radius " << outerRadius << ", " << seconds << " s"
            << std::endl;
}

// The configuration of the issue: the mid-length inner ring pushed, only the tube's ends held. Measured: here the
// one-shot maps of both kernels only inflate the tube (every volume ratio > 1; no inverted tetrahedron and no wall
// crossing for pushes of 6 to 30, with 8 or 12 pushed points): nothing holds the outer wall back.
// ThickTubeBlownSegment below is the variant of the figure in which the one-shot maps fold.
class ThickTube : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    s_Tube = MakeTubeCase(TubeSetup{});
  }
  static void
  TearDownTestSuite()
  {
    s_Tube.reset();
  }
  static std::unique_ptr<TubeCase> s_Tube;
};
std::unique_ptr<TubeCase> ThickTube::s_Tube;
} // namespace

TEST_F(ThickTube, SetUpIsTheFigure)
{
  const TubeCase & tube = *s_Tube;
  const double volume = TubeVolume(TubeInnerRadius, TubeOuterRadius, TubeLength, TubeAround);
  EXPECT_NEAR(SignedVolumes(tube.Mesh.Vertices, tube.Mesh.Tetrahedra).sum(), volume, 1e-9 * volume);
  // The walls are disjoint before the deformation, and the pushed targets lie beyond the outer wall.
  EXPECT_EQ(WallCrossings(tube.Boundary, tube.Walls, tube.Mesh.Vertices), 0);
  EXPECT_EQ(tube.Pushed, 12);
  EXPECT_EQ(tube.Source.rows(), 12 + 4 * 8);
  for (Eigen::Index k = 0; k < tube.Pushed; ++k)
  {
    EXPECT_NEAR(tube.Source.row(k).head<2>().norm(), TubeInnerRadius, 1e-12);
    EXPECT_NEAR(tube.Target.row(k).head<2>().norm(), TubeInnerRadius + TubePush, 1e-12);
    EXPECT_DOUBLE_EQ(tube.Source(k, 2), 0.5 * TubeLength);
  }
  EXPECT_TRUE(tube.Source.bottomRows(32) == tube.Target.bottomRows(32));
  std::cout << "tube: " << tube.Mesh.Vertices.rows() << " vertices, " << tube.Mesh.Tetrahedra.rows()
            << " tetrahedra (TetGen " << tube.TetGenSeconds << " s), " << tube.Source.rows() << " landmarks ("
            << tube.Pushed << " pushed by " << TubePush << "), tolerance " << tube.Tolerance << std::endl;
}

TEST_F(ThickTube, OneShotRBFOnlyInflatesWhenNothingHoldsTheOuterWall)
{
  // The measurement that made ThickTubeBlownSegment the figure's test: with only the ends held, the one-shot maps
  // inflate the tube without folding it.
  for (KernelType type : { KernelType::Biharmonic, KernelType::ThinPlateSpline })
  {
    RadialKernel kernel;
    kernel.Type = type;
    const OneShotMeshDeformation oneShot =
      DeformTetrahedralMeshOneShot(s_Tube->Mesh, s_Tube->Source, s_Tube->Target, kernel);
    EXPECT_EQ(oneShot.InvertedTetrahedra, 0) << kernel.Describe();
    EXPECT_EQ(WallCrossings(s_Tube->Boundary, s_Tube->Walls, oneShot.Positions), 0) << kernel.Describe();
  }
}

TEST_F(ThickTube, FoldoverFreeDeformationPushesTheOuterWallAhead)
{
  ExpectFoldoverFreeTube(*s_Tube, "tube, ends held");
}

TEST_F(ThickTube, VertexPositionsAreTheCompositeMapAtTheVertices)
{
  const TubeCase & tube = *s_Tube;
  FoldoverFreeDeformationOptions options;
  options.Tolerance = tube.Tolerance;
  const TetrahedralMeshDeformationResult result = DeformTetrahedralMesh(tube.Mesh, tube.Source, tube.Target, options);
  const PointMatrix<3> mapped = result.Deformation.Map.TransformPoints(tube.Mesh.Vertices);
  ASSERT_EQ(mapped.rows(), result.Deformation.Positions.rows());
  EXPECT_LT((mapped - result.Deformation.Positions).cwiseAbs().maxCoeff(), 1e-9 * TubeLength);
  // Something moved: the pushed ring went by TubePush.
  EXPECT_GT((result.Deformation.Positions - tube.Mesh.Vertices).rowwise().norm().maxCoeff(), 0.9 * TubePush);
  // The connectivity is the input's: the deformed mesh's region boundary is made of the same triangles.
  const TriangleSurface deformedBoundary =
    RegionBoundarySurface(TetrahedralMesh{ result.Deformation.Positions, tube.Mesh.Tetrahedra, tube.Mesh.Regions });
  EXPECT_TRUE(deformedBoundary.Triangles == tube.Boundary.Triangles);
  EXPECT_TRUE(deformedBoundary.Vertices == result.Deformation.Positions);
  // det J of the smooth map at the vertices (the Core's accumulated log) is positive too.
  EXPECT_GT(result.Deformation.MinimumJacobianDeterminant(), 0.0);
}

namespace
{
// The same push with the outer wall also held on the bands next to the pushed ring (z = L/2 -+ L/12, at the pushed
// angles): only the segment between them is blown up. The held outer-wall points keep the outer wall back, so the
// one-shot map drags the inner wall through it; the foldover-free map has to bulge the outer wall out between the
// held points. Parameter: TetGen's maximum tetrahedron volume (0: the default refinement only).
class ThickTubeBlownSegment : public ::testing::TestWithParam<double>
{
protected:
  void
  SetUp() override
  {
    TubeSetup setup;
    setup.HeldOuterBands = { TubeAlong / 2 - 1, TubeAlong / 2 + 1 };
    setup.MaximumVolume = GetParam();
    m_Tube = MakeTubeCase(setup);
    std::ostringstream label;
    label << "blown segment (" << m_Tube->Mesh.Tetrahedra.rows() << " tetrahedra)";
    m_Label = label.str();
  }
  std::unique_ptr<TubeCase> m_Tube;
  std::string m_Label;
};

} // namespace

TEST_P(ThickTubeBlownSegment, OneShotRBFInvertsTetrahedraAndDragsTheInnerWallThroughTheOuter)
{
  ExpectOneShotFoldsTheTube(*m_Tube, m_Label);
}

TEST_P(ThickTubeBlownSegment, FoldoverFreeDeformationPushesTheOuterWallAhead)
{
  // Measured with TPS: the default and the max-volume-2 meshes converge in 3 iterations; the finest (max volume 0.5,
  // 75k tetrahedra) stalls short of the targets with no tetrahedron inverted and the walls apart, which is what is
  // asserted there (see RandomLandmarksInABoxReachTheirTargetsOrStopHonestly for why a fixed mesh can stall).
  ExpectFoldoverFreeTube(*m_Tube, m_Label, GetParam() != 0.5);
}

namespace
{
std::string
TubeMeshName(const ::testing::TestParamInfo<double> & parameter)
{
  if (parameter.param == 0.0)
  {
    return "DefaultRefinement";
  }
  return parameter.param >= 1.0 ? "MaximumVolume" + std::to_string(int(parameter.param)) : "MaximumVolumeHalf";
}
} // namespace
INSTANTIATE_TEST_SUITE_P(TubeMeshes, ThickTubeBlownSegment, ::testing::Values(0.0, 2.0, 0.5), TubeMeshName);

// ---------------------------------------------------------------------------------------------------------------
// Randomized hard cases: 30 landmarks in a box with large random displacements.

namespace
{
// A box of side 80 (about 12k tetrahedra) and, per seed, 30 random landmarks at least 10 inside it, each moved by up
// to 12 in every coordinate.
const TetrahedralMesh &
RandomCaseBox()
{
  static const TetrahedralMesh mesh = []
  {
    TetrahedralizationOptions meshing;
    meshing.MaximumVolume = 100.0;
    return Tetrahedralize({ MakeBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(80.0)) }, meshing, "box");
  }();
  return mesh;
}

void
RandomLandmarks(unsigned int seed, PointMatrix<3> & source, PointMatrix<3> & target, double amplitude = 12.0)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> position(10.0, 70.0);
  std::uniform_real_distribution<double> displacement(-amplitude, amplitude);
  source.resize(30, 3);
  target.resize(30, 3);
  for (Eigen::Index k = 0; k < source.rows(); ++k)
  {
    for (int d = 0; d < 3; ++d)
    {
      source(k, d) = position(random);
      target(k, d) = source(k, d) + displacement(random);
    }
  }
}

constexpr unsigned int RandomCases = 5;
} // namespace

TEST(DeformTetrahedralMesh, RandomLandmarksInABoxNeverInvert)
{
  const TetrahedralMesh & mesh = RandomCaseBox();
  std::cout << "box: " << mesh.Vertices.rows() << " vertices, " << mesh.Tetrahedra.rows() << " tetrahedra" << std::endl;
  EXPECT_GE(mesh.Tetrahedra.rows(), 5000);
  EXPECT_LE(mesh.Tetrahedra.rows(), 20000);
  FoldoverFreeDeformationOptions options;
  options.Tolerance = 1e-3 * MeanEdgeLength(mesh);
  unsigned int foldingCases = 0;
  for (unsigned int seed = 1; seed <= RandomCases; ++seed)
  {
    PointMatrix<3> source;
    PointMatrix<3> target;
    RandomLandmarks(seed, source, target);
    const OneShotMeshDeformation oneShot = DeformTetrahedralMeshOneShot(mesh, source, target, RadialKernel{});
    foldingCases += oneShot.InvertedTetrahedra > 0 ? 1 : 0;
    const auto start = std::chrono::steady_clock::now();
    const TetrahedralMeshDeformationResult result = DeformTetrahedralMesh(mesh, source, target, options);
    const double seconds = SecondsSince(start);
    const Eigen::VectorXd ratios = SignedVolumes(result.Deformation.Positions, mesh.Tetrahedra)
                                     .cwiseQuotient(SignedVolumes(mesh.Vertices, mesh.Tetrahedra));
    EXPECT_EQ(result.InvertedTetrahedra, 0) << "seed " << seed;
    EXPECT_GT(ratios.minCoeff(), 0.0) << "seed " << seed;
    std::cout << "seed " << seed << ": one-shot biharmonic inverts " << oneShot.InvertedTetrahedra
              << " tetrahedra (min ratio " << oneShot.MinimumVolumeRatio << "); foldover-free "
              << result.Deformation.Iterations.size() << " iterations, converged " << result.Deformation.Converged
              << ", residual " << result.Deformation.Residual << ", min ratio " << ratios.minCoeff() << ", "
              << result.LimitedSteps << " limited steps / " << result.Halvings << " halvings, rerouted "
              << result.Deformation.ReroutedPairs << ", " << seconds << " s" << std::endl;
  }
  EXPECT_GE(foldingCases, 3u) << "the one-shot map should fold in most of these cases";
}

// Where the iteration on a fixed mesh reaches the targets and where it stops short. The smooth composite map keeps
// det J > 0 at every vertex, but between vertices it may bend more than a tetrahedron can follow linearly; the
// per-tetrahedron check then halves the steps until the iteration stalls, short of the targets and with no
// tetrahedron inverted (traced: a single flat tetrahedron at the box boundary, the smooth map's det J 1.34 at its
// centroid). Measured on this box (12k tetrahedra, mean edge 7.3) with 30 landmarks, converged of 5: TPS 5 / 1 / 0
// at displacements +-3 / +-6 / +-12, biharmonic 4 / 2 / 0. Asserted: TPS (tetwarp's default) converges at +-3, and
// every case, converged or not, inverts nothing and reports its residual honestly.
TEST(DeformTetrahedralMesh, RandomLandmarksInABoxReachTheirTargetsOrStopHonestly)
{
  const TetrahedralMesh & mesh = RandomCaseBox();
  const double tolerance = 1e-3 * MeanEdgeLength(mesh);
  for (const KernelType type : { KernelType::ThinPlateSpline, KernelType::Biharmonic })
  {
    FoldoverFreeDeformationOptions options;
    options.Tolerance = tolerance;
    options.Kernel.Type = type;
    for (const double amplitude : { 3.0, 6.0, 12.0 })
    {
      unsigned int converged = 0;
      for (unsigned int seed = 1; seed <= RandomCases; ++seed)
      {
        PointMatrix<3> source;
        PointMatrix<3> target;
        RandomLandmarks(seed, source, target, amplitude);
        const TetrahedralMeshDeformationResult result = DeformTetrahedralMesh(mesh, source, target, options);
        const double residual = LandmarkResidual(result.Deformation.Map, source, target);
        EXPECT_EQ(result.InvertedTetrahedra, 0);
        EXPECT_EQ(result.Deformation.Converged, residual < tolerance)
          << options.Kernel.Describe() << " +-" << amplitude << " seed " << seed << ": residual " << residual;
        EXPECT_FALSE(result.Deformation.StopReason.empty());
        if (amplitude <= 3.0 && type == KernelType::ThinPlateSpline)
        {
          EXPECT_TRUE(result.Deformation.Converged)
            << options.Kernel.Describe() << " seed " << seed << ": " << result.Deformation.StopReason;
        }
        converged += result.Deformation.Converged ? 1 : 0;
      }
      std::cout << options.Kernel.Describe() << ", displacements +-" << amplitude << ": " << converged << " of "
                << RandomCases << " converged" << std::endl;
    }
  }
}

// ---------------------------------------------------------------------------------------------------------------
// A real bone: the femur of CGAL's data, bent by 30 degrees.

namespace
{
// `count` well-spread rows of `points` among `candidates` (farthest-point sampling from the first candidate).
std::vector<Eigen::Index>
SpreadSelection(const PointMatrix<3> & points, const std::vector<Eigen::Index> & candidates, int count)
{
  std::vector<Eigen::Index> chosen{ candidates.front() };
  std::vector<double> distance(candidates.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < count && chosen.size() < candidates.size())
  {
    std::size_t farthest = 0;
    for (std::size_t k = 0; k < candidates.size(); ++k)
    {
      distance[k] = std::min(distance[k], (points.row(candidates[k]) - points.row(chosen.back())).norm());
      farthest = distance[k] > distance[farthest] ? k : farthest;
    }
    chosen.push_back(candidates[farthest]);
  }
  return chosen;
}
} // namespace

TEST(DeformTetrahedralMesh, BendsTheRealFemurWithoutInversion)
{
  const std::string path = ExtractCGALMesh("femur.off", "DeformTetrahedralMesh_Femur");
  if (path.empty())
  {
    GTEST_SKIP() << "femur.off from data.tar.gz of Debian package " << CGALDataPackage << " is not installed";
  }
  const TriangleSurface surface = ReadSurface(path);
  TetrahedralizationReport report;
  const TetrahedralMesh mesh = Tetrahedralize({ surface }, {}, path, &report);

  // Long axis: the principal direction of the surface vertices.
  const Eigen::RowVector3d centre = surface.Vertices.colwise().mean();
  const Eigen::MatrixXd centred = surface.Vertices.rowwise() - centre;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(centred.transpose() * centred);
  const Eigen::Vector3d axis = principal.eigenvectors().col(2);
  const Eigen::Vector3d across = principal.eigenvectors().col(1);
  const Eigen::VectorXd along = centred * axis;
  const double low = along.minCoeff();
  const double high = along.maxCoeff();
  std::vector<Eigen::Index> lowEnd;
  std::vector<Eigen::Index> highEnd;
  for (Eigen::Index v = 0; v < along.size(); ++v)
  {
    if (along(v) < low + 0.1 * (high - low))
    {
      lowEnd.push_back(v);
    }
    if (along(v) > high - 0.1 * (high - low))
    {
      highEnd.push_back(v);
    }
  }
  std::sort(lowEnd.begin(), lowEnd.end(), [&](Eigen::Index a, Eigen::Index b) { return along(a) < along(b); });
  std::sort(highEnd.begin(), highEnd.end(), [&](Eigen::Index a, Eigen::Index b) { return along(a) > along(b); });
  const std::vector<Eigen::Index> held = SpreadSelection(surface.Vertices, lowEnd, 6);
  const std::vector<Eigen::Index> turned = SpreadSelection(surface.Vertices, highEnd, 6);
  ASSERT_EQ(held.size(), 6u);
  ASSERT_EQ(turned.size(), 6u);

  // Held end fixed; the other end rotated by 30 degrees about an axis across the bone through its centre.
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(30.0 * Pi / 180.0, across).toRotationMatrix();
  PointMatrix<3> source(12, 3);
  PointMatrix<3> target(12, 3);
  for (int k = 0; k < 6; ++k)
  {
    source.row(k) = surface.Vertices.row(held[std::size_t(k)]);
    target.row(k) = source.row(k);
    source.row(6 + k) = surface.Vertices.row(turned[std::size_t(k)]);
    target.row(6 + k) = centre + (rotation * (source.row(6 + k) - centre).transpose()).transpose();
  }
  FoldoverFreeDeformationOptions options;
  options.Tolerance = 1e-3 * MeanEdgeLength(mesh);
  const auto start = std::chrono::steady_clock::now();
  const TetrahedralMeshDeformationResult result = DeformTetrahedralMesh(mesh, source, target, options);
  const double seconds = SecondsSince(start);
  const Eigen::VectorXd ratios = SignedVolumes(result.Deformation.Positions, mesh.Tetrahedra)
                                   .cwiseQuotient(SignedVolumes(mesh.Vertices, mesh.Tetrahedra));
  EXPECT_EQ(result.InvertedTetrahedra, 0);
  EXPECT_GT(ratios.minCoeff(), 0.0);
  EXPECT_TRUE(result.Deformation.Converged) << result.Deformation.StopReason;
  const double residual = LandmarkResidual(result.Deformation.Map, source, target);
  EXPECT_LT(residual, options.Tolerance);

  const OneShotMeshDeformation oneShot = DeformTetrahedralMeshOneShot(mesh, source, target, RadialKernel{});
  ::testing::Test::RecordProperty("Vertices", std::to_string(mesh.Vertices.rows()));
  ::testing::Test::RecordProperty("Tetrahedra", std::to_string(mesh.Tetrahedra.rows()));
  ::testing::Test::RecordProperty("TetGenSeconds", std::to_string(report.Seconds));
  ::testing::Test::RecordProperty("DeformationSeconds", std::to_string(seconds));
  ::testing::Test::RecordProperty("Iterations", std::to_string(result.Deformation.Iterations.size()));
  std::cout << "femur: " << surface.Vertices.rows() << " surface vertices, length " << high - low << "; mesh "
            << mesh.Vertices.rows() << " vertices, " << mesh.Tetrahedra.rows() << " tetrahedra (TetGen "
            << report.Seconds << " s); foldover-free " << result.Deformation.Iterations.size()
            << " iterations, converged " << result.Deformation.Converged << ", residual " << residual << " (tolerance "
            << options.Tolerance << "), min volume ratio " << ratios.minCoeff() << ", " << result.Halvings
            << " halvings, " << seconds << " s; one-shot biharmonic inverts " << oneShot.InvertedTetrahedra
            << std::endl;
}

// ---------------------------------------------------------------------------------------------------------------
// Bad input.

TEST(DeformTetrahedralMesh, RejectsBadLandmarks)
{
  TetrahedralMesh mesh;
  mesh.Vertices = CornerPositions();
  mesh.Tetrahedra = OneTetrahedron();
  PointMatrix<3> source(4, 3);
  source << 0.1, 0.1, 0.1, 0.5, 0.1, 0.1, 0.1, 0.5, 0.1, 0.1, 0.1, 0.5;
  PointMatrix<3> target = source;
  target(0, 0) += 0.05;

  const PointMatrix<3> fewer = target.topRows(3);
  EXPECT_THROW(DeformTetrahedralMesh(mesh, source, fewer, {}), InputError);
  EXPECT_THROW(DeformTetrahedralMeshOneShot(mesh, source, fewer, RadialKernel{}), InputError);

  PointMatrix<3> coincident = source;
  coincident.row(3) = coincident.row(1);
  EXPECT_THROW(DeformTetrahedralMesh(mesh, coincident, target, {}), InputError);
  EXPECT_THROW(DeformTetrahedralMeshOneShot(mesh, coincident, target, RadialKernel{}), InputError);

  PointMatrix<3> notFinite = target;
  notFinite(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(DeformTetrahedralMesh(mesh, source, notFinite, {}), InputError);

  // The valid case works, so the throws above are about the landmarks.
  EXPECT_NO_THROW(DeformTetrahedralMesh(mesh, source, target, {}));
}

TEST(DeformTetrahedralMesh, RejectsAFoldedMesh)
{
  TetrahedralMesh mesh;
  mesh.Vertices.resize(5, 3);
  mesh.Vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  mesh.Tetrahedra.resize(2, 4);
  mesh.Tetrahedra << 0, 1, 2, 3, 1, 2, 4, 3; // the second one negatively oriented
  PointMatrix<3> source(4, 3);
  source << 0.1, 0.1, 0.1, 0.5, 0.1, 0.1, 0.1, 0.5, 0.1, 0.1, 0.1, 0.5;
  const std::string message = InputErrorMessage([&] { DeformTetrahedralMesh(mesh, source, source, {}); });
  EXPECT_TRUE(Contains(message, "both orientations")) << message;
}
