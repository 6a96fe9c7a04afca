// The library form of `foldfree tetwarp`: a label region to TetGen, and the warp with its report.
#include "ffTetrahedralMeshWarp.h"

#include "ffTetMeshTestSurfaces.h"

#include <gtest/gtest.h>

#include <sstream>

namespace
{
using namespace foldfree;
using namespace foldfree::testing;

TEST(TetrahedralMeshWarp, MovesABoxOntoLandmarksWithoutFoldingAndReportsIt)
{
  TetrahedralizationOptions meshing;
  meshing.MaximumVolume = 200.0;
  const TetrahedralMeshInput input =
    TetrahedralizeClosedSurfaces({ MakeBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(40.0)) }, meshing, "box");
  ASSERT_TRUE(input.Tetrahedralized);
  EXPECT_TRUE(input.TetGenJSON().contains("switches"));
  // Two points move towards each other along x, three hold: the box is squeezed.
  PointMatrix<3> fixed(5, 3), moving(5, 3);
  fixed << 10, 20, 20, 30, 20, 20, 20, 10, 20, 20, 30, 20, 20, 20, 10;
  moving << 14, 20, 20, 26, 20, 20, 20, 10, 20, 20, 30, 20, 20, 20, 10;
  TetrahedralMeshWarpSettings settings;
  settings.Deformation.Tolerance = 0.0; // the mesh's own scale
  settings.CompareOneShot = true;
  double lastProgress = -1.0;
  settings.Progress = [&lastProgress](double fraction) { lastProgress = fraction; };
  const TetrahedralMeshWarpResult result = WarpTetrahedralMesh(input.Mesh, fixed, moving, settings);
  EXPECT_TRUE(result.Solve.Converged) << result.Solve.StopReason;
  EXPECT_DOUBLE_EQ(lastProgress, 1.0);
  EXPECT_NEAR(result.Solve.Tolerance, 1e-3 * MeanEdgeLength(input.Mesh), 1e-15) << "the default tolerance";
  ASSERT_EQ(result.Constraints.Residuals.size(), 5u);
  EXPECT_LT(result.Constraints.Residuals[0], result.Solve.Tolerance);
  EXPECT_EQ(result.Quality.Folded, 0u);
  EXPECT_EQ(result.Quality.Elements, std::size_t(input.Mesh.Tetrahedra.rows()));
  EXPECT_GT(result.Quality.MinimumDeterminant, 0.0);
  EXPECT_LT(result.Quality.MinimumDeterminant, 1.0) << "the box was squeezed";
  EXPECT_EQ(result.BoundaryIntersections, 0);
  ASSERT_TRUE(result.OneShot);
  const nlohmann::json json = result.ToJSON();
  EXPECT_EQ(json["quality"]["element"], "tetrahedron");
  EXPECT_EQ(json["solve"]["unit"], "model");
  EXPECT_EQ(json["constraints"]["count"], 5);
  EXPECT_EQ(json["mesh"]["tetrahedra"], input.Mesh.Tetrahedra.rows());
  EXPECT_TRUE(json["baselines"]["one_shot"]["quality"].contains("folded"));
}

TEST(TetrahedralMeshWarp, TetrahedralizesALabelRegionOfAVolume)
{
  ScalarVolume labels;
  labels.Size = { 20, 20, 20 };
  labels.Values.assign(20 * 20 * 20, 0.0f);
  for (int k = 5; k < 15; ++k)
  {
    for (int j = 5; j < 15; ++j)
    {
      for (int i = 5; i < 15; ++i)
      {
        labels.Values[std::size_t(i + 20 * (j + 20 * k))] = 3.0f;
      }
    }
  }
  LabelTetrahedralizationSettings settings;
  settings.Label = 3.0;
  std::ostringstream log;
  const TetrahedralMeshInput input = TetrahedralizeLabelRegion(labels, settings, "the cube", log);
  EXPECT_NE(log.str().find("label surface:"), std::string::npos) << log.str();
  EXPECT_GT(input.Mesh.Tetrahedra.rows(), 0);
  // The region is 10 voxels wide; marching cubes puts the surface half a voxel inside the labelled voxel centres.
  EXPECT_NEAR(SignedVolumes(input.Mesh.Vertices, input.Mesh.Tetrahedra).sum(), 1000.0, 150.0);
  settings.Label = 7.0;
  EXPECT_THROW(TetrahedralizeLabelRegion(labels, settings, "the cube", log), std::exception);
}

} // namespace
