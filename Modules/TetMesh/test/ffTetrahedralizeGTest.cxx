#include "ffTetrahedralize.h"

#include "ffSurfaceChecks.h"
#include "ffSurfaceIO.h"
#include "ffTetMeshTestHelpers.h"
#include "ffTetMeshTestSurfaces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include <chrono>
#include <cmath>
#include <iostream>

namespace
{
using namespace foldfree;
using namespace foldfree::testing;

const Eigen::Vector3d BoxLower(-5, 0, 1);
const Eigen::Vector3d BoxUpper(5, 8, 13);
constexpr double BoxVolume = 10.0 * 8.0 * 12.0;
constexpr double BoxArea = 2.0 * (10 * 8 + 10 * 12 + 8 * 12);

void
ExpectAllPositive(const TetrahedralMesh & mesh)
{
  const Eigen::VectorXd volumes = SignedVolumes(mesh.Vertices, mesh.Tetrahedra);
  EXPECT_EQ((volumes.array() <= 0.0).count(), 0) << "of " << volumes.size() << " tetrahedra";
}

double
TotalVolume(const TetrahedralMesh & mesh)
{
  return SignedVolumes(mesh.Vertices, mesh.Tetrahedra).sum();
}

double
RegionVolume(const TetrahedralMesh & mesh, int region)
{
  const Eigen::VectorXd volumes = SignedVolumes(mesh.Vertices, mesh.Tetrahedra);
  double sum = 0.0;
  for (Eigen::Index t = 0; t < volumes.size(); ++t)
  {
    sum += RegionOf(mesh, t) == region ? volumes(t) : 0.0;
  }
  return sum;
}

// A shell: sphere of radius 20 around a sphere of radius 10, same centre.
TriangleSurface
OuterSphere()
{
  return MakeSphere(20.0, Eigen::Vector3d::Zero(), 32, 16);
}

TriangleSurface
InnerSphere()
{
  return MakeSphere(10.0, Eigen::Vector3d::Zero(), 24, 12);
}
} // namespace

TEST(Tetrahedralize, BoxVolumeIsExactAndEveryTetrahedronPositive)
{
  const TriangleSurface box = MakeBox(BoxLower, BoxUpper);
  TetrahedralizationReport report;
  const TetrahedralMesh mesh = Tetrahedralize({ box }, {}, "box", &report);
  ASSERT_GT(mesh.Tetrahedra.rows(), 0);
  ExpectAllPositive(mesh);
  // Steiner points lie on the box's faces or inside it, so the tetrahedra fill the box exactly.
  EXPECT_NEAR(TotalVolume(mesh), BoxVolume, 1e-9 * BoxVolume);
  EXPECT_TRUE(mesh.Regions.size() == 0 || (mesh.Regions.array() == 1).all());
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_GE(mesh.Vertices(v, d), BoxLower(d) - 1e-12);
      EXPECT_LE(mesh.Vertices(v, d), BoxUpper(d) + 1e-12);
    }
  }
  EXPECT_EQ(report.InputComponents, 1);
  EXPECT_EQ(report.MaterialRegions, 1);
  EXPECT_NE(report.Switches.find("q1.5"), std::string::npos) << report.Switches;

  const TriangleSurface boundary = RegionBoundarySurface(mesh);
  const SurfaceCheckReport check = CheckSurface(boundary, true);
  EXPECT_TRUE(check.Closed);
  EXPECT_TRUE(check.ConsistentlyOriented);
  EXPECT_EQ(check.EulerCharacteristic, 2);
  EXPECT_EQ(check.SelfIntersectingPairs, 0);
  EXPECT_NEAR(SurfaceArea(boundary), BoxArea, 1e-9 * BoxArea);
  // Outward orientation: the boundary encloses the box's volume with a positive sign.
  EXPECT_NEAR(SignedVolume(boundary), BoxVolume, 1e-9 * BoxVolume);
  EXPECT_TRUE((IntegerCellArray(boundary, "RegionInside").array() == 1).all());
  EXPECT_TRUE((IntegerCellArray(boundary, "RegionOutside").array() == 0).all());
  // Every boundary triangle lies in a face of the box.
  for (Eigen::Index t = 0; t < boundary.Triangles.rows(); ++t)
  {
    bool onFace = false;
    for (int d = 0; d < 3 && !onFace; ++d)
    {
      for (double plane : { BoxLower(d), BoxUpper(d) })
      {
        bool all = true;
        for (int c = 0; c < 3; ++c)
        {
          all = all && std::abs(boundary.Vertices(boundary.Triangles(t, c), d) - plane) < 1e-12;
        }
        onFace = onFace || all;
      }
    }
    EXPECT_TRUE(onFace) << "boundary triangle " << t;
  }
}

TEST(Tetrahedralize, MaximumVolumeBoundsEveryTetrahedron)
{
  const TriangleSurface box = MakeBox(BoxLower, BoxUpper);
  const Eigen::Index unlimited = Tetrahedralize({ box }, {}, "box").Tetrahedra.rows();
  Eigen::Index previous = unlimited;
  for (double limit : { 20.0, 5.0, 1.0 })
  {
    TetrahedralizationOptions options;
    options.MaximumVolume = limit;
    TetrahedralizationReport report;
    const TetrahedralMesh mesh = Tetrahedralize({ box }, options, "box", &report);
    const Eigen::VectorXd volumes = SignedVolumes(mesh.Vertices, mesh.Tetrahedra);
    EXPECT_GT(volumes.minCoeff(), 0.0);
    // TetGen -a: no tetrahedron larger than the limit.
    EXPECT_LE(volumes.maxCoeff(), limit * (1.0 + 1e-12)) << "limit " << limit;
    EXPECT_NEAR(volumes.sum(), BoxVolume, 1e-9 * BoxVolume);
    // At least the box's volume over the limit, and more than with a looser limit.
    EXPECT_GE(double(mesh.Tetrahedra.rows()), BoxVolume / limit);
    EXPECT_GT(mesh.Tetrahedra.rows(), previous) << "limit " << limit;
    EXPECT_NE(report.Switches.find("a"), std::string::npos) << report.Switches;
    previous = mesh.Tetrahedra.rows();
  }
}

TEST(Tetrahedralize, MinimumDihedralAngleRefinesSlivers)
{
  // Side 80 and a volume limit of 100 (the randomized deformation box): the dihedral-angle target adds points where
  // the radius-edge ratio alone leaves flat tetrahedra, so the worst shape (volume / longest edge^3) improves.
  const TriangleSurface box = MakeBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(80.0));
  const auto worstShape = [](const TetrahedralMesh & mesh)
  {
    const Eigen::VectorXd volumes = SignedVolumes(mesh.Vertices, mesh.Tetrahedra);
    double worst = std::numeric_limits<double>::infinity();
    for (Eigen::Index t = 0; t < volumes.size(); ++t)
    {
      double longest = 0.0;
      for (int a = 0; a < 4; ++a)
      {
        for (int b = a + 1; b < 4; ++b)
        {
          longest = std::max(
            longest, (mesh.Vertices.row(mesh.Tetrahedra(t, a)) - mesh.Vertices.row(mesh.Tetrahedra(t, b))).norm());
        }
      }
      worst = std::min(worst, volumes(t) / (longest * longest * longest));
    }
    return worst;
  };
  TetrahedralizationOptions options;
  options.MaximumVolume = 100.0;
  TetrahedralizationReport plainReport;
  const TetrahedralMesh plain = Tetrahedralize({ box }, options, "box", &plainReport);
  options.MinimumDihedralAngle = 15.0;
  TetrahedralizationReport angleReport;
  const TetrahedralMesh refined = Tetrahedralize({ box }, options, "box", &angleReport);
  EXPECT_EQ(plainReport.Switches.find('/'), std::string::npos) << plainReport.Switches;
  EXPECT_NE(angleReport.Switches.find("q1.5/15"), std::string::npos) << angleReport.Switches;
  EXPECT_GT(refined.Tetrahedra.rows(), plain.Tetrahedra.rows());
  EXPECT_GT(worstShape(refined), worstShape(plain));
  EXPECT_NEAR(SignedVolumes(refined.Vertices, refined.Tetrahedra).sum(), 80.0 * 80.0 * 80.0, 1e-6 * 80.0 * 80.0 * 80.0);
  std::cout << "box 80, a100: " << plain.Tetrahedra.rows() << " tetrahedra, worst shape " << worstShape(plain) / 0.11785
            << " of a regular tetrahedron's; with -q1.5/15: " << refined.Tetrahedra.rows() << ", "
            << worstShape(refined) / 0.11785 << std::endl;
  options.MinimumDihedralAngle = 40.0;
  EXPECT_THROW(Tetrahedralize({ box }, options, "box"), InputError);
}

TEST(Tetrahedralize, NoQualityRefinementStillFillsTheBox)
{
  TetrahedralizationOptions options;
  options.RadiusEdgeRatio = 0.0;
  TetrahedralizationReport report;
  const TetrahedralMesh mesh = Tetrahedralize({ MakeBox(BoxLower, BoxUpper) }, options, "box", &report);
  EXPECT_EQ(report.Switches.find('q'), std::string::npos) << report.Switches;
  ExpectAllPositive(mesh);
  EXPECT_NEAR(TotalVolume(mesh), BoxVolume, 1e-9 * BoxVolume);
  // The constrained Delaunay tetrahedralization of the 8 corners needs no Steiner point.
  EXPECT_EQ(mesh.Vertices.rows(), 8);
}

TEST(Tetrahedralize, ShellWithInwardInnerWallIsOneRegion)
{
  const TriangleSurface outer = OuterSphere();
  const TriangleSurface inner = Inverted(InnerSphere());
  TetrahedralizationReport report;
  const TetrahedralMesh mesh = Tetrahedralize({ outer, inner }, {}, "shell", &report);
  ExpectAllPositive(mesh);
  EXPECT_EQ(report.InputComponents, 2);
  EXPECT_EQ(report.MaterialRegions, 1);
  EXPECT_TRUE(mesh.Regions.size() == 0 || (mesh.Regions.array() == 1).all());
  // The cavity is not meshed: winding number 0 there. The inner sphere's signed volume is negative.
  const double expected = SignedVolume(outer) + SignedVolume(inner);
  ASSERT_LT(SignedVolume(inner), 0.0);
  EXPECT_NEAR(TotalVolume(mesh), expected, 1e-9 * expected);
  // No vertex inside the cavity (all at radius >= 10 cos(pi/12), the inner polyhedron's inradius bound).
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    EXPECT_GT(mesh.Vertices.row(v).norm(), 10.0 * std::cos(3.14159265358979 / 12.0) - 1e-9);
  }
  // The boundary is two closed surfaces: the outer sphere facing out, the inner one facing the cavity.
  const TriangleSurface boundary = RegionBoundarySurface(mesh);
  const SurfaceCheckReport check = CheckSurface(boundary, true);
  EXPECT_TRUE(check.Closed);
  EXPECT_TRUE(check.ConsistentlyOriented);
  EXPECT_EQ(check.Components, 2);
  EXPECT_EQ(check.EulerCharacteristic, 4);
  EXPECT_NEAR(SignedVolume(boundary), expected, 1e-9 * expected);
}

TEST(Tetrahedralize, NestedOutwardSpheresGiveTwoRegionsUnderTheWindingRule)
{
  const TriangleSurface outer = OuterSphere();
  const TriangleSurface inner = InnerSphere();
  TetrahedralizationReport report;
  const TetrahedralMesh mesh = Tetrahedralize({ outer, inner }, {}, "nested", &report);
  ExpectAllPositive(mesh);
  ASSERT_EQ(mesh.Regions.size(), mesh.Tetrahedra.rows());
  EXPECT_EQ(report.MaterialRegions, 2);
  EXPECT_EQ(mesh.Regions.minCoeff(), 1);
  EXPECT_EQ(mesh.Regions.maxCoeff(), 2);
  EXPECT_NEAR(TotalVolume(mesh), SignedVolume(outer), 1e-9 * SignedVolume(outer));
  // Region 2 is the deeper one: the inner ball.
  EXPECT_NEAR(RegionVolume(mesh, 2), SignedVolume(inner), 1e-9 * SignedVolume(inner));
  EXPECT_NEAR(RegionVolume(mesh, 1), SignedVolume(outer) - SignedVolume(inner), 1e-9 * SignedVolume(outer));
  // Every region-2 tetrahedron lies inside the inner sphere.
  for (Eigen::Index t = 0; t < mesh.Tetrahedra.rows(); ++t)
  {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int c = 0; c < 4; ++c)
    {
      centroid += mesh.Vertices.row(mesh.Tetrahedra(t, c)).transpose() / 4.0;
    }
    EXPECT_EQ(mesh.Regions(t) == 2, std::lround(WindingNumber(inner, centroid)) == 1) << "tetrahedron " << t;
  }

  // The interface: triangles with region 2 inside and region 1 outside, together the inner sphere facing out.
  const TriangleSurface boundary = RegionBoundarySurface(mesh);
  const Eigen::VectorXi inside = IntegerCellArray(boundary, "RegionInside");
  const Eigen::VectorXi outside = IntegerCellArray(boundary, "RegionOutside");
  ASSERT_EQ(inside.size(), boundary.Triangles.rows());
  ASSERT_EQ(outside.size(), boundary.Triangles.rows());
  Eigen::VectorXi kind(boundary.Triangles.rows());
  for (Eigen::Index t = 0; t < kind.size(); ++t)
  {
    const bool isInterface = inside(t) == 2 && outside(t) == 1;
    const bool isOuter = inside(t) == 1 && outside(t) == 0;
    EXPECT_TRUE(isInterface || isOuter) << "triangle " << t << ": " << inside(t) << "/" << outside(t);
    kind(t) = isInterface ? 1 : 0;
  }
  const TriangleSurface interface = SelectTriangles(boundary, kind, 1);
  ASSERT_GT(interface.Triangles.rows(), 0);
  const SurfaceCheckReport check = CheckSurface(interface, true);
  EXPECT_TRUE(check.Closed);
  EXPECT_TRUE(check.ConsistentlyOriented);
  EXPECT_EQ(check.EulerCharacteristic, 2);
  EXPECT_NEAR(SignedVolume(interface), SignedVolume(inner), 1e-9 * SignedVolume(inner));
  EXPECT_NEAR(SurfaceArea(interface), SurfaceArea(inner), 1e-9 * SurfaceArea(inner));
  const TriangleSurface skin = SelectTriangles(boundary, kind, 0);
  EXPECT_NEAR(SignedVolume(skin), SignedVolume(outer), 1e-9 * SignedVolume(outer));
}

TEST(Tetrahedralize, EvenOddRuleMeshesOnlyTheShell)
{
  const TriangleSurface outer = OuterSphere();
  const TriangleSurface inner = InnerSphere();
  TetrahedralizationOptions options;
  options.Domain = DomainRule::EvenOdd;
  const TetrahedralMesh mesh = Tetrahedralize({ outer, inner }, options, "nested");
  ExpectAllPositive(mesh);
  EXPECT_TRUE(mesh.Regions.size() == 0 || (mesh.Regions.array() == 1).all());
  const double expected = SignedVolume(outer) - SignedVolume(inner);
  EXPECT_NEAR(TotalVolume(mesh), expected, 1e-9 * expected);
  // Orientation does not matter under the even-odd rule: the flipped inner wall gives the same shell.
  const TetrahedralMesh flipped = Tetrahedralize({ outer, Inverted(inner) }, options, "shell");
  EXPECT_NEAR(TotalVolume(flipped), expected, 1e-9 * expected);
}

TEST(Tetrahedralize, FilledRuleMeshesEverythingInsideTheOuterSurface)
{
  const TriangleSurface outer = OuterSphere();
  const TriangleSurface inner = InnerSphere();
  TetrahedralizationOptions options;
  options.Domain = DomainRule::Filled;
  for (const TriangleSurface & wall : { inner, Inverted(inner) })
  {
    const TetrahedralMesh mesh = Tetrahedralize({ outer, wall }, options, "filled");
    ExpectAllPositive(mesh);
    EXPECT_NEAR(TotalVolume(mesh), SignedVolume(outer), 1e-9 * SignedVolume(outer));
    EXPECT_NEAR(RegionVolume(mesh, 2), SignedVolume(inner), 1e-9 * SignedVolume(inner));
  }
}

TEST(Tetrahedralize, InwardFacingSurfaceMeshesNothingUnderTheWindingRule)
{
  const std::string message = InputErrorMessage([] { Tetrahedralize({ Inverted(InnerSphere()) }, {}, "inside-out"); });
  EXPECT_TRUE(Contains(message, "inside-out")) << message;
  EXPECT_TRUE(Contains(message, "no region is material")) << message;
  // The even-odd rule ignores orientation and meshes the ball.
  TetrahedralizationOptions options;
  options.Domain = DomainRule::EvenOdd;
  const TetrahedralMesh mesh = Tetrahedralize({ Inverted(InnerSphere()) }, options, "inside-out");
  EXPECT_NEAR(TotalVolume(mesh), SignedVolume(InnerSphere()), 1e-9 * SignedVolume(InnerSphere()));
}

TEST(Tetrahedralize, ThickTubeVolumeIsExact)
{
  const TriangleSurface tube = MakeTube(10.0, 13.0, 60.0, 24, 12);
  TetrahedralizationReport report;
  const TetrahedralMesh mesh = Tetrahedralize({ tube }, {}, "tube", &report);
  ExpectAllPositive(mesh);
  const double expected = TubeVolume(10.0, 13.0, 60.0, 24);
  EXPECT_NEAR(TotalVolume(mesh), expected, 1e-9 * expected);
  const TriangleSurface boundary = RegionBoundarySurface(mesh);
  const SurfaceCheckReport check = CheckSurface(boundary, true);
  EXPECT_TRUE(check.Closed);
  EXPECT_EQ(check.EulerCharacteristic, 0);
  EXPECT_EQ(check.Components, 1);
  // The boundary subdivides the input walls: the same area per wall.
  const Eigen::VectorXi inputWalls = IntegerCellArray(tube, "Wall");
  const Eigen::VectorXi walls = ClassifyTubeWalls(boundary);
  for (TubeWall wall : { TubeWall::Outer, TubeWall::Inner, TubeWall::End })
  {
    const double area = SurfaceArea(SelectTriangles(tube, inputWalls, int(wall)));
    EXPECT_NEAR(SurfaceArea(SelectTriangles(boundary, walls, int(wall))), area, 1e-9 * area) << int(wall);
  }
  std::cout << "tube: " << mesh.Vertices.rows() << " vertices, " << mesh.Tetrahedra.rows() << " tetrahedra, "
            << report.Seconds << " s (TetGen -" << report.Switches << ")" << std::endl;
}

namespace
{
void
TetrahedralizeRealMesh(const std::string & name)
{
  const std::string path = ExtractCGALMesh(name, "Tetrahedralize_" + name);
  if (path.empty())
  {
    GTEST_SKIP() << name << " from data.tar.gz of Debian package " << CGALDataPackage
                 << " is not installed (apt-get install " << CGALDataPackage << ")";
  }
  const TriangleSurface surface = ReadSurface(path);
  TetrahedralizationReport report;
  const TetrahedralMesh mesh = Tetrahedralize({ surface }, {}, path, &report);
  ExpectAllPositive(mesh);
  const double expected = SignedVolume(surface);
  ASSERT_GT(expected, 0.0) << name << " is expected to face outward";
  EXPECT_NEAR(TotalVolume(mesh), expected, 1e-6 * expected);
  const SurfaceCheckReport check = CheckSurface(RegionBoundarySurface(mesh), false);
  EXPECT_TRUE(check.Closed);
  EXPECT_EQ(check.EulerCharacteristic, CheckSurface(surface, false).EulerCharacteristic);
  ::testing::Test::RecordProperty("SurfaceVertices", std::to_string(surface.Vertices.rows()));
  ::testing::Test::RecordProperty("MeshVertices", std::to_string(mesh.Vertices.rows()));
  ::testing::Test::RecordProperty("Tetrahedra", std::to_string(mesh.Tetrahedra.rows()));
  ::testing::Test::RecordProperty("TetGenSeconds", std::to_string(report.Seconds));
  std::cout << name << ": surface " << surface.Vertices.rows() << " vertices / " << surface.Triangles.rows()
            << " triangles -> " << mesh.Vertices.rows() << " vertices, " << mesh.Tetrahedra.rows() << " tetrahedra in "
            << report.Seconds << " s (TetGen -" << report.Switches << ")" << std::endl;
}
} // namespace

TEST(Tetrahedralize, RealFemurFromCGAL)
{
  TetrahedralizeRealMesh("femur.off");
}

TEST(Tetrahedralize, RealHandFromCGAL)
{
  TetrahedralizeRealMesh("hand.off");
}

TEST(Tetrahedralize, RejectsAnOpenSurface)
{
  TriangleSurface open = MakeBox(BoxLower, BoxUpper);
  open.Triangles.conservativeResize(open.Triangles.rows() - 1, 3);
  const std::string message = InputErrorMessage([&] { Tetrahedralize({ open }, {}, "open.off"); });
  EXPECT_TRUE(Contains(message, "open.off")) << message;
  EXPECT_TRUE(Contains(message, "not closed")) << message;
}

TEST(Tetrahedralize, RejectsInterpenetratingBoxesInOneSurface)
{
  const TriangleSurface a = MakeBox(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 10));
  const TriangleSurface b = MakeBox(Eigen::Vector3d(5.5, 4.25, 3.75), Eigen::Vector3d(15.5, 14.25, 13.75));
  const std::string message = InputErrorMessage([&] { Tetrahedralize({ MergeSurfaces({ a, b }) }, {}, "two.off"); });
  EXPECT_TRUE(Contains(message, "two.off")) << message;
  EXPECT_TRUE(Contains(message, "intersect")) << message;
}

TEST(Tetrahedralize, RejectsNestedSurfacesThatCross)
{
  // The inner box pokes out of the outer one through its +x face.
  const TriangleSurface outer = MakeBox(Eigen::Vector3d(-10, -10, -10), Eigen::Vector3d(10, 10, 10));
  const TriangleSurface inner = MakeBox(Eigen::Vector3d(-4.5, -3.25, -2.75), Eigen::Vector3d(14.5, 3.75, 2.25));
  const std::string message = InputErrorMessage([&] { Tetrahedralize({ outer, inner }, {}, "crossing"); });
  EXPECT_TRUE(Contains(message, "crossing")) << message;
  EXPECT_TRUE(Contains(message, "intersect")) << message;
}

TEST(Tetrahedralize, RejectsRadiusEdgeRatioBelowTetGensLimit)
{
  TetrahedralizationOptions options;
  options.RadiusEdgeRatio = 1.0;
  const std::string message =
    InputErrorMessage([&] { Tetrahedralize({ MakeBox(BoxLower, BoxUpper) }, options, "box"); });
  EXPECT_TRUE(Contains(message, "1.1")) << message;
  options.RadiusEdgeRatio = 1.5;
  options.MaximumVolume = -1.0;
  EXPECT_THROW(Tetrahedralize({ MakeBox(BoxLower, BoxUpper) }, options, "box"), InputError);
}

TEST(Tetrahedralize, RejectsAnEmptyList)
{
  const std::string message = InputErrorMessage([] { Tetrahedralize({}, {}, "nothing"); });
  EXPECT_TRUE(Contains(message, "nothing")) << message;
  EXPECT_FALSE(message.empty());
}

TEST(Tetrahedralize, MergeSurfacesOffsetsIndices)
{
  const TriangleSurface a = MakeBox(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const TriangleSurface b = MakeBox(Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(4, 2, 1));
  const TriangleSurface merged = MergeSurfaces({ a, b });
  ASSERT_EQ(merged.Vertices.rows(), 16);
  ASSERT_EQ(merged.Triangles.rows(), 24);
  EXPECT_TRUE(merged.Vertices.topRows(8) == a.Vertices);
  EXPECT_TRUE(merged.Vertices.bottomRows(8) == b.Vertices);
  EXPECT_TRUE(merged.Triangles.topRows(12) == a.Triangles);
  EXPECT_TRUE(merged.Triangles.bottomRows(12) == (b.Triangles.array() + 8).matrix());
  EXPECT_DOUBLE_EQ(SignedVolume(merged), 1.0 + 2.0);
}
