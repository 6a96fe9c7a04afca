// DeformPlanarDomain as a library user calls it: the constraint points inserted into the mesh, the baselines only
// when asked, and the report pieces (solve, constraints, quality) measured independently here.
#include "ffPlanarDeformation.h"

#include "ffInputErrorMessage.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using namespace foldfree;

// The smallest doubled signed area of the mesh's triangles.
double
DoubleSignedAreasOf(const PlanarMesh & mesh)
{
  double smallest = INFINITY;
  for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
  {
    const Eigen::RowVector2d a = mesh.Vertices.row(mesh.Triangles(t, 0));
    const Eigen::RowVector2d b = mesh.Vertices.row(mesh.Triangles(t, 1)) - a;
    const Eigen::RowVector2d c = mesh.Vertices.row(mesh.Triangles(t, 2)) - a;
    smallest = std::min(smallest, b.x() * c.y() - b.y() * c.x());
  }
  return smallest;
}

// A 10 x 10 square as a grid of unit cells, the corners held and a point inside a triangle pulled sideways.
PlanarConstraints
PullInside()
{
  PlanarConstraints constraints;
  constraints.Sources.resize(5, 2);
  constraints.Targets.resize(5, 2);
  constraints.Sources << 0, 0, 10, 0, 0, 10, 10, 10, 4.25, 5.75;
  constraints.Targets << 0, 0, 10, 0, 0, 10, 10, 10, 6.0, 6.5;
  return constraints;
}

TEST(PlanarDeformation, ConstraintsAreReachedWithoutAFoldAndTheBaselinesRunOnlyWhenAsked)
{
  const PlanarMesh mesh = TriangulateRectangle(10.0, 10.0, 1.0);
  const PlanarConstraints constraints = PullInside();
  PlanarDeformationSettings settings;
  settings.Unit = "pixel";
  const PlanarDeformationResult result = DeformPlanarDomain(mesh, constraints, settings);
  EXPECT_EQ(result.InputVertices, 121);
  EXPECT_EQ(result.MeshVertices, 122) << "the point inside a triangle becomes a vertex";
  EXPECT_NEAR(result.Tolerance, 1e-2, 1e-15) << "default: 1e-3 of the domain's larger side";
  ASSERT_TRUE(result.Deformation.Converged) << result.Deformation.StopReason;
  EXPECT_FALSE(result.Baselines.has_value());
  // Each constraint vertex at its target, measured here from the positions.
  double largest = 0.0;
  for (std::size_t k = 0; k < result.ConstraintVertices.size(); ++k)
  {
    largest = std::max(
      largest,
      (result.Deformation.Positions.row(result.ConstraintVertices[k]) - constraints.Targets.row(Eigen::Index(k)))
        .norm());
  }
  EXPECT_LE(largest, result.Tolerance);

  const nlohmann::json json = result.ToJSON();
  EXPECT_FALSE(json.contains("baselines"));
  EXPECT_EQ(json["solve"]["unit"], "pixel");
  EXPECT_TRUE(json["solve"]["converged"].get<bool>());
  EXPECT_EQ(json["constraints"]["count"], 5);
  EXPECT_NEAR(json["constraints"]["max_residual"].get<double>(), largest, 1e-12);
  EXPECT_EQ(json["quality"]["element"], "triangle");
  EXPECT_EQ(json["quality"]["elements"], result.Deformation.Triangles.rows());
  EXPECT_EQ(json["quality"]["folded"], 0);
  EXPECT_GT(json["quality"]["min_det_j"].get<double>(), 0.0);
  EXPECT_EQ(json["constraint_vertices_inserted"], 1);

  settings.CompareBaselines = true;
  const PlanarDeformationResult compared = DeformPlanarDomain(mesh, constraints, settings);
  ASSERT_TRUE(compared.Baselines.has_value());
  const nlohmann::json comparedJSON = compared.ToJSON();
  ASSERT_TRUE(comparedJSON.contains("baselines"));
  EXPECT_TRUE(comparedJSON["baselines"].contains("arap"));
  EXPECT_TRUE(comparedJSON["baselines"].contains("eigenvalue_clamping"));
  // The baselines do not change the foldover-free result.
  EXPECT_EQ(compared.Deformation.Positions, result.Deformation.Positions);
}

TEST(PlanarDeformation, QualityIsTheTriangleAreaRatio)
{
  // One triangle scaled by 2 along x: det J = 2.
  ShapeDeformationResult deformation;
  deformation.RestVertices.resize(3, 2);
  deformation.RestVertices << 0, 0, 1, 0, 0, 1;
  deformation.Positions.resize(3, 2);
  deformation.Positions << 0, 0, 2, 0, 0, 1;
  deformation.Triangles.resize(1, 3);
  deformation.Triangles << 0, 1, 2;
  const QualityReport quality = ShapeQualityReport(deformation);
  EXPECT_EQ(quality.Elements, 1u);
  EXPECT_EQ(quality.Folded, 0u);
  EXPECT_NEAR(quality.MinimumDeterminant, 2.0, 1e-15);
  EXPECT_NEAR(quality.MaximumDeterminant, 2.0, 1e-15);
  // Mirrored: folded.
  deformation.Positions << 0, 0, -1, 0, 0, 1;
  EXPECT_EQ(ShapeQualityReport(deformation).Folded, 1u);
}

TEST(PlanarDeformation, ASurfaceInTheXYPlaneIsTurnedCounterClockwise)
{
  PointMatrix<3> vertices(4, 3);
  vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  TriangleMatrix clockwise(2, 3);
  clockwise << 0, 2, 1, 0, 3, 2;
  bool reversed = false;
  const PlanarMesh mesh = PlanarMeshFromSurface(vertices, clockwise, "--mesh 'q.off'", reversed);
  EXPECT_TRUE(reversed);
  EXPECT_GT(DoubleSignedAreasOf(mesh), 0.0);
  vertices(2, 2) = 0.5;
  EXPECT_TRUE(
    foldfree::testing::Contains(foldfree::testing::InputErrorMessage(
                                  [&] { PlanarMeshFromSurface(vertices, clockwise, "--mesh 'q.off'", reversed); }),
                                "--mesh 'q.off': the mesh is not planar"));
}

} // namespace
