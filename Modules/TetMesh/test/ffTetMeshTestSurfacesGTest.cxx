// The test surfaces themselves: a wrong generator would make every TetMesh test meaningless.
#include "ffTetMeshTestSurfaces.h"

#include "ffSurfaceChecks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using namespace foldfree;
using namespace foldfree::testing;

constexpr double Pi = 3.14159265358979323846;

void
ExpectClosedOrientedManifold(const TriangleSurface & surface, long eulerCharacteristic)
{
  const SurfaceCheckReport check = CheckSurface(surface, true);
  EXPECT_TRUE(check.Closed);
  EXPECT_TRUE(check.ConsistentlyOriented);
  EXPECT_EQ(check.BoundaryEdges, 0);
  EXPECT_EQ(check.NonManifoldEdges, 0);
  EXPECT_EQ(check.DegenerateTriangles, 0);
  EXPECT_EQ(check.SelfIntersectingPairs, 0);
  EXPECT_EQ(check.Components, 1);
  EXPECT_EQ(check.EulerCharacteristic, eulerCharacteristic);
  // Every edge of a closed triangle surface has two triangles: 3 F = 2 E.
  EXPECT_EQ(3 * check.Triangles, 2 * check.Edges);
}

// Area of the regular polygon with `around` corners on a circle of radius rho.
double
PolygonArea(double rho, int around)
{
  return 0.5 * around * rho * rho * std::sin(2.0 * Pi / around);
}
} // namespace

TEST(TetMeshTestSurfaces, BoxIsClosedOutwardAndEnclosesItsVolume)
{
  const TriangleSurface box = MakeBox(Eigen::Vector3d(-5, 0, 1), Eigen::Vector3d(5, 8, 13));
  EXPECT_EQ(box.Vertices.rows(), 8);
  EXPECT_EQ(box.Triangles.rows(), 12);
  ExpectClosedOrientedManifold(box, 2);
  // 10 x 8 x 12, exactly: the coordinates and the divergence-theorem sum are small integers.
  EXPECT_DOUBLE_EQ(SignedVolume(box), 960.0);
  EXPECT_DOUBLE_EQ(SurfaceArea(box), 2.0 * (10 * 8 + 10 * 12 + 8 * 12));
  // Each face's normal points away from the centre.
  const Eigen::Vector3d centre(0, 4, 7);
  for (Eigen::Index t = 0; t < box.Triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = box.Vertices.row(box.Triangles(t, 0)).transpose();
    EXPECT_GT(TriangleNormal(box, t).dot(a - centre), 0.0) << "triangle " << t;
  }
  EXPECT_NEAR(WindingNumber(box, centre), 1.0, 1e-9);
  EXPECT_NEAR(WindingNumber(box, Eigen::Vector3d(20, 4, 7)), 0.0, 1e-9);
}

TEST(TetMeshTestSurfaces, SphereIsClosedOutwardAndEnclosesThePolyhedralVolume)
{
  const double radius = 20.0;
  const int around = 24;
  const int rings = 12;
  const Eigen::Vector3d centre(1, 2, 3);
  const TriangleSurface sphere = MakeSphere(radius, centre, around, rings);
  EXPECT_EQ(sphere.Vertices.rows(), 2 + (rings - 1) * around);
  EXPECT_EQ(sphere.Triangles.rows(), 2 * around * (rings - 1));
  ExpectClosedOrientedManifold(sphere, 2);
  for (Eigen::Index v = 0; v < sphere.Vertices.rows(); ++v)
  {
    EXPECT_NEAR((sphere.Vertices.row(v).transpose() - centre).norm(), radius, 1e-12);
  }
  // The bands' quads are isosceles trapezoids (planar), so the polyhedron is a stack of frusta of pyramids on
  // similar regular polygons, with pyramids at the poles: V = sum h/3 (A1 + A2 + sqrt(A1 A2)).
  double volume = 0.0;
  for (int i = 0; i < rings; ++i)
  {
    const double a1 = PolygonArea(radius * std::sin(Pi * i / rings), around);
    const double a2 = PolygonArea(radius * std::sin(Pi * (i + 1) / rings), around);
    const double h = radius * (std::cos(Pi * i / rings) - std::cos(Pi * (i + 1) / rings));
    volume += h / 3.0 * (a1 + a2 + std::sqrt(a1 * a2));
  }
  EXPECT_NEAR(SignedVolume(sphere), volume, 1e-12 * volume);
  EXPECT_LT(volume, 4.0 / 3.0 * Pi * radius * radius * radius);
  EXPECT_NEAR(WindingNumber(sphere, centre), 1.0, 1e-9);
}

TEST(TetMeshTestSurfaces, CylinderIsClosedOutwardAndEnclosesThePrismVolume)
{
  const TriangleSurface cylinder = MakeCylinder(7.0, 30.0, 20, 6);
  ExpectClosedOrientedManifold(cylinder, 2);
  const double volume = CylinderVolume(7.0, 30.0, 20);
  EXPECT_NEAR(volume, PolygonArea(7.0, 20) * 30.0, 1e-12 * volume);
  EXPECT_NEAR(SignedVolume(cylinder), volume, 1e-12 * volume);
  EXPECT_NEAR(WindingNumber(cylinder, Eigen::Vector3d(0, 0, 15)), 1.0, 1e-9);
}

TEST(TetMeshTestSurfaces, TubeIsOneClosedGenusOneSurfaceWithTaggedWalls)
{
  const double r1 = 10.0;
  const double r2 = 13.0;
  const double length = 60.0;
  const int around = 24;
  const int along = 12;
  const TriangleSurface tube = MakeTube(r1, r2, length, around, along);
  // A torus-like closed surface: V - E + F = 0.
  ExpectClosedOrientedManifold(tube, 0);
  const double volume = TubeVolume(r1, r2, length, around);
  EXPECT_NEAR(volume, (PolygonArea(r2, around) - PolygonArea(r1, around)) * length, 1e-12 * volume);
  EXPECT_NEAR(SignedVolume(tube), volume, 1e-12 * volume);

  const Eigen::VectorXi walls = IntegerCellArray(tube, "Wall");
  ASSERT_EQ(walls.size(), tube.Triangles.rows());
  EXPECT_EQ((walls.array() == int(TubeWall::Outer)).count(), 2 * around * along);
  EXPECT_EQ((walls.array() == int(TubeWall::Inner)).count(), 2 * around * along);
  EXPECT_EQ((walls.array() == int(TubeWall::End)).count(), 4 * around);
  for (Eigen::Index t = 0; t < tube.Triangles.rows(); ++t)
  {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c)
    {
      centroid += tube.Vertices.row(tube.Triangles(t, c)).transpose() / 3.0;
    }
    const Eigen::Vector3d radial = Eigen::Vector3d(centroid.x(), centroid.y(), 0).normalized();
    const Eigen::Vector3d normal = TriangleNormal(tube, t);
    switch (TubeWall(walls(t)))
    {
      case TubeWall::Outer:
        EXPECT_GT(normal.dot(radial), 0.9) << "outer triangle " << t;
        EXPECT_GT(centroid.head<2>().norm(), 0.5 * (r1 + r2));
        break;
      case TubeWall::Inner:
        EXPECT_LT(normal.dot(radial), -0.9) << "inner triangle " << t << " must face the axis";
        EXPECT_LT(centroid.head<2>().norm(), 0.5 * (r1 + r2));
        break;
      case TubeWall::End:
        EXPECT_NEAR(std::abs(normal.z()), 1.0, 1e-12);
        EXPECT_EQ(normal.z() > 0, centroid.z() > 0.5 * length) << "end triangle " << t;
        break;
    }
  }
  // The geometric classification used on tetrahedralized tubes agrees with the tags.
  EXPECT_EQ(ClassifyTubeWalls(tube), walls);
  // Inner and outer walls are disjoint surfaces: no intersecting pair.
  EXPECT_EQ(CountIntersectingTrianglePairs(SelectTriangles(tube, walls, int(TubeWall::Inner)),
                                           SelectTriangles(tube, walls, int(TubeWall::Outer))),
            0);
  // The material is between the walls; the hole and the outside are not enclosed.
  EXPECT_NEAR(WindingNumber(tube, Eigen::Vector3d(11.5, 0, 30)), 1.0, 1e-9);
  EXPECT_NEAR(WindingNumber(tube, Eigen::Vector3d(0, 0, 30)), 0.0, 1e-9);
  EXPECT_NEAR(WindingNumber(tube, Eigen::Vector3d(20, 0, 30)), 0.0, 1e-9);
}

TEST(TetMeshTestSurfaces, InvertedFlipsOrientation)
{
  const TriangleSurface sphere = MakeSphere(10.0, Eigen::Vector3d::Zero(), 16, 8);
  const TriangleSurface flipped = Inverted(sphere);
  ExpectClosedOrientedManifold(flipped, 2);
  EXPECT_NEAR(SignedVolume(flipped), -SignedVolume(sphere), 1e-12 * SignedVolume(sphere));
  EXPECT_NEAR(WindingNumber(flipped, Eigen::Vector3d::Zero()), -1.0, 1e-9);
  for (Eigen::Index t = 0; t < sphere.Triangles.rows(); ++t)
  {
    EXPECT_NEAR(TriangleNormal(flipped, t).dot(TriangleNormal(sphere, t)), -1.0, 1e-12);
  }
}
