#include "ffTetrahedralMesh.h"

#include "ffSurfaceChecks.h"
#include "ffTetMeshTestHelpers.h"
#include "ffTetMeshTestSurfaces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{
using namespace foldfree;
using namespace foldfree::testing;

// The unit corner tetrahedron (0, 1, 2, 3), volume 1/6, and its neighbour (1, 2, 3, 4) across the face (1, 2, 3),
// volume 2/6 (corner 4 = (1, 1, 1) is at distance 2/sqrt(3) from the plane x + y + z = 1, whose triangle has area
// sqrt(3)/2).
TetrahedralMesh
TwoTetrahedra()
{
  TetrahedralMesh mesh;
  mesh.Vertices.resize(5, 3);
  mesh.Vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  mesh.Tetrahedra.resize(2, 4);
  mesh.Tetrahedra << 0, 1, 2, 3, 1, 2, 3, 4;
  return mesh;
}
} // namespace

TEST(TetrahedralMesh, SignedVolumesFollowTheCornerOrder)
{
  const TetrahedralMesh mesh = TwoTetrahedra();
  const Eigen::VectorXd volumes = SignedVolumes(mesh.Vertices, mesh.Tetrahedra);
  ASSERT_EQ(volumes.size(), 2);
  EXPECT_DOUBLE_EQ(volumes(0), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(volumes(1), 2.0 / 6.0);
  CellMatrix<4> swapped = mesh.Tetrahedra;
  swapped.col(2).swap(swapped.col(3));
  EXPECT_DOUBLE_EQ(SignedVolumes(mesh.Vertices, swapped)(0), -1.0 / 6.0);
  // Scaling by 2 in every direction multiplies volumes by 8.
  const PointMatrix<3> scaled = 2.0 * mesh.Vertices;
  EXPECT_DOUBLE_EQ(SignedVolumes(scaled, mesh.Tetrahedra)(1), 16.0 / 6.0);
}

TEST(TetrahedralMesh, RegionBoundarySurfaceHasTheOuterFacesAndTheInterface)
{
  TetrahedralMesh mesh = TwoTetrahedra();
  // One region: the 6 faces of the union, facing out, enclosing 1/6 + 2/6.
  const TriangleSurface boundary = RegionBoundarySurface(mesh);
  EXPECT_EQ(boundary.Triangles.rows(), 6);
  const SurfaceCheckReport check = CheckSurface(boundary, true);
  EXPECT_TRUE(check.Closed);
  EXPECT_TRUE(check.ConsistentlyOriented);
  EXPECT_DOUBLE_EQ(SignedVolume(boundary), 0.5);
  EXPECT_TRUE(boundary.Vertices == mesh.Vertices);

  // Two regions: the shared face (1, 2, 3) becomes an interface facing out of region 2 (the deeper one).
  mesh.Regions.resize(2);
  mesh.Regions << 1, 2;
  const TriangleSurface split = RegionBoundarySurface(mesh);
  ASSERT_EQ(split.Triangles.rows(), 7);
  const Eigen::VectorXi inside = IntegerCellArray(split, "RegionInside");
  const Eigen::VectorXi outside = IntegerCellArray(split, "RegionOutside");
  int interfaces = 0;
  for (Eigen::Index t = 0; t < split.Triangles.rows(); ++t)
  {
    if (outside(t) != 0)
    {
      ++interfaces;
      EXPECT_EQ(inside(t), 2);
      EXPECT_EQ(outside(t), 1);
      // Out of tetrahedron 1 means towards corner 0, the origin: the normal is -(1, 1, 1)/sqrt(3).
      EXPECT_NEAR(TriangleNormal(split, t).dot(Eigen::Vector3d(1, 1, 1).normalized()), -1.0, 1e-12);
    }
  }
  EXPECT_EQ(interfaces, 1);
  EXPECT_EQ((inside.array() == 1).count(), 3);
  EXPECT_EQ((inside.array() == 2).count(), 4);
}

TEST(TetrahedralMesh, CompactSurfaceKeepsOnlyUsedVertices)
{
  TetrahedralMesh mesh = TwoTetrahedra();
  mesh.Regions.resize(2);
  mesh.Regions << 1, 2;
  TriangleSurface boundary = RegionBoundarySurface(mesh);
  // Keep the interface only: it uses vertices 1, 2, 3.
  const Eigen::VectorXi outside = IntegerCellArray(boundary, "RegionOutside");
  const TriangleSurface interface = SelectTriangles(boundary, outside, 1);
  const TriangleSurface compact = CompactSurface(interface);
  ASSERT_EQ(compact.Vertices.rows(), 3);
  ASSERT_EQ(compact.Triangles.rows(), 1);
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_TRUE(compact.Vertices.row(compact.Triangles(0, c)) == interface.Vertices.row(interface.Triangles(0, c)));
  }
  EXPECT_NEAR(SurfaceArea(compact), std::sqrt(3.0) / 2.0, 1e-15);
}

TEST(TetrahedralMesh, MeanEdgeLengthCountsEachEdgeOnce)
{
  TetrahedralMesh mesh = TwoTetrahedra();
  mesh.Tetrahedra.conservativeResize(1, 4);
  // The corner tetrahedron: three unit edges and three diagonals of length sqrt(2).
  EXPECT_DOUBLE_EQ(MeanEdgeLength(mesh), (3.0 + 3.0 * std::sqrt(2.0)) / 6.0);
  // Both: 9 distinct edges (6 + 3 new from corner 4, each of length sqrt(2)).
  EXPECT_DOUBLE_EQ(MeanEdgeLength(TwoTetrahedra()), (3.0 + 6.0 * std::sqrt(2.0)) / 9.0);
}

TEST(TetrahedralMesh, ValidateNamesWhatIsWrong)
{
  auto message = [](TetrahedralMesh mesh)
  { return InputErrorMessage([&] { ValidateTetrahedralMesh(mesh, "given.vtu"); }); };
  TetrahedralMesh mesh = TwoTetrahedra();
  EXPECT_EQ(message(mesh), "");

  TetrahedralMesh empty = mesh;
  empty.Tetrahedra.resize(0, 4);
  EXPECT_TRUE(Contains(message(empty), "no tetrahedra")) << message(empty);

  TetrahedralMesh outOfRange = mesh;
  outOfRange.Tetrahedra(1, 3) = 5;
  const std::string range = message(outOfRange);
  EXPECT_TRUE(Contains(range, "given.vtu")) << range;
  EXPECT_TRUE(Contains(range, "tetrahedron 1")) << range;

  TetrahedralMesh repeated = mesh;
  repeated.Tetrahedra(0, 3) = 1;
  EXPECT_TRUE(Contains(message(repeated), "tetrahedron 0")) << message(repeated);

  TetrahedralMesh notFinite = mesh;
  notFinite.Vertices(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(message(notFinite), "vertex 4")) << message(notFinite);

  TetrahedralMesh flat = mesh;
  flat.Vertices.row(3) << 0.25, 0.25, 0.0; // corner 3 into the plane z = 0 of corners 0, 1, 2
  const std::string zero = message(flat);
  EXPECT_TRUE(Contains(zero, "tetrahedron 0")) << zero;
  EXPECT_TRUE(Contains(zero, "zero volume")) << zero;

  TetrahedralMesh regions = mesh;
  regions.Regions = Eigen::VectorXi::Ones(3);
  EXPECT_TRUE(Contains(message(regions), "region")) << message(regions);

  // A third tetrahedron on the face (1, 2, 3) makes it a face of three tetrahedra.
  TetrahedralMesh nonManifold = mesh;
  nonManifold.Vertices.conservativeResize(6, 3);
  nonManifold.Vertices.row(5) << 2, 2, 2;
  nonManifold.Tetrahedra.conservativeResize(3, 4);
  nonManifold.Tetrahedra.row(2) << 1, 2, 3, 5;
  const std::string manifold = message(nonManifold);
  EXPECT_TRUE(Contains(manifold, "more than two tetrahedra")) << manifold;
}
