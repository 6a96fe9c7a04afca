// The library form of `foldfree partition`, `smooth` and `skinslide`: the mesh pair, its partition, the smoothing of
// one mesh and skin sliding, with the records their reports are made of.
#include "ffMeshPairProcessing.h"

#include "ffInputError.h"
#include "ffSurfaceIO.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace
{
using namespace foldfree;

// A planar (n+1) x (n+1) grid over [0, 1]^2 in z = 0, two counter-clockwise triangles per cell.
TriangleSurface
Grid(int n)
{
  TriangleSurface grid;
  grid.Vertices.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
  {
    for (int i = 0; i <= n; ++i)
    {
      grid.Vertices.row(j * (n + 1) + i) << double(i) / n, double(j) / n, 0.0;
    }
  }
  grid.Triangles.resize(2 * n * n, 3);
  int t = 0;
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      const int a = j * (n + 1) + i;
      grid.Triangles.row(t++) << a, a + 1, a + n + 2;
      grid.Triangles.row(t++) << a, a + n + 2, a + n + 1;
    }
  }
  return grid;
}

// The left half compressed to 0.6 of its width, the right half stretched to 1.4.
PointMatrix<3>
SqueezeAndStretch(const PointMatrix<3> & vertices)
{
  PointMatrix<3> moved = vertices;
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
  {
    const double x = vertices(v, 0);
    moved(v, 0) = x < 0.5 ? 0.6 * x : 0.3 + 1.4 * (x - 0.5);
  }
  return moved;
}

TEST(MeshPairProcessing, ReadsThePairFromFilesOrLandmarks)
{
  const auto folder = foldfree::testing::TestOutputDirectory("MeshPairProcessing.Read");
  const TriangleSurface before = Grid(6);
  TriangleSurface after = before;
  after.Vertices = SqueezeAndStretch(before.Vertices);
  WriteSurface((folder / "before.off").string(), before);
  WriteSurface((folder / "after.off").string(), after);
  const MeshPair pair = ReadMeshPair({ (folder / "before.off").string(), (folder / "after.off").string(), "" });
  EXPECT_EQ(pair.BoundaryLoops, 1u);
  EXPECT_FALSE(pair.Deformation);
  EXPECT_LT((pair.After.Vertices - after.Vertices).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(pair.After.Triangles, before.Triangles);

  // Md from landmarks: the corners and two points off the plane hold, the centre moves a little.
  std::ofstream(folder / "pairs.csv") << "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n"
                                         "0,0,0,0,0,0\n1,0,0,1,0,0\n0,1,0,0,1,0\n1,1,0,1,1,0\n0.5,0.5,1,0.5,0.5,1\n"
                                         "0.5,0.5,-1,0.5,0.5,-1\n0.5,0.5,0,0.55,0.5,0\n";
  const MeshPair made = ReadMeshPair({ (folder / "before.off").string(), "", (folder / "pairs.csv").string() });
  ASSERT_TRUE(made.Deformation);
  EXPECT_EQ(made.Deformation->Landmarks, 7);
  EXPECT_GT(made.Deformation->MinimumVertexDeterminant, 0.0);
  const nlohmann::json json = made.Deformation->ToJSON();
  EXPECT_EQ(json["landmark_file"], (folder / "pairs.csv").string());
  EXPECT_LT(json["max_residual"].get<double>(), 1e-3);
  EXPECT_THROW(ReadMeshPair({ (folder / "before.off").string(), "", "" }), InputError);
}

TEST(MeshPairProcessing, PartitionFindsTheCompressedAndTheStretchedHalf)
{
  MeshPair pair;
  pair.Before = Grid(24);
  pair.After = pair.Before;
  pair.After.Vertices = SqueezeAndStretch(pair.Before.Vertices);
  const MeshPairPartition result = PartitionMeshPair(pair, PartitionOptions{});
  const Eigen::Index faces = pair.Before.Triangles.rows();
  EXPECT_EQ(result.StretchFaces + result.CompressionFaces + result.UndeformedFaces, faces);
  // Every face of the left half is compressed, every face of the right half stretched.
  EXPECT_EQ(result.CompressionFaces, faces / 2);
  EXPECT_EQ(result.StretchFaces, faces / 2);
  const TriangleSurface labelled = result.LabelledSurface(pair.Before);
  ASSERT_EQ(labelled.CellData.size(), 3u);
  EXPECT_EQ(labelled.CellData[2].Name, "DetA");
  const nlohmann::json json = result.ToJSON();
  EXPECT_DOUBLE_EQ(json["min_det_a"].get<double>(), result.Partition.Attribute.minCoeff());
  EXPECT_LT(json["min_det_a"].get<double>(), 1.0);
  EXPECT_GT(json["max_det_a"].get<double>(), 1.0);
  EXPECT_EQ(json["compression_faces"], faces / 2);
  EXPECT_EQ(json["region_records"].size(), std::size_t(result.Partition.Regions));
}

TEST(MeshPairProcessing, TangentSmoothingReshapesJitteredTriangles)
{
  TriangleSurface grid = Grid(16);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (Eigen::Index v = 0; v < grid.Vertices.rows(); ++v)
  {
    const double x = grid.Vertices(v, 0), y = grid.Vertices(v, 1);
    if (x > 0.0 && x < 1.0 && y > 0.0 && y < 1.0)
    {
      grid.Vertices(v, 0) += jitter(random);
      grid.Vertices(v, 1) += jitter(random);
    }
  }
  const TriangleMeshSmoothing result = SmoothTriangleMesh(grid.Vertices, grid.Triangles, {});
  EXPECT_EQ(result.Method, "tangent");
  EXPECT_GT(result.Smoothing.Iterations, 0);
  EXPECT_GT(result.After.MinimumAngle, result.Before.MinimumAngle);
  EXPECT_NEAR(result.MeanNormalMovement, 0.0, 1e-12) << "a plane stays in its plane";
  const nlohmann::json json = result.ToJSON();
  EXPECT_EQ(json["iteration_count"], result.Smoothing.Iterations);
  EXPECT_DOUBLE_EQ(json["lambda"].get<double>(), TangentPlaneSmoothingOptions{}.StepLength);
  const TriangleMeshSmoothing flow = SmoothTriangleMesh(grid.Vertices, grid.Triangles, { false, 2, 0.5, false });
  EXPECT_EQ(flow.Method, "curvature-flow");
  EXPECT_EQ(flow.IterationLimit, 2);
}

TEST(MeshPairProcessing, SkinSlidingAnUndeformedPairMovesNothing)
{
  MeshPair pair;
  pair.Before.Vertices.resize(4, 3);
  pair.Before.Vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  pair.Before.Triangles.resize(4, 3);
  pair.Before.Triangles << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  pair.After = pair.Before;
  SkinSlidingOptions options;
  options.Partition.MinimumRegionFaces = 1;
  const MeshPairSkinSliding result = SkinSlideMeshPair(pair, SkinSlidingMethod::GraphLaplacian, options);
  EXPECT_EQ(result.Report.MovedVertices, 0);
  EXPECT_DOUBLE_EQ((result.Positions - pair.Before.Vertices).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(result.SlidSurface(pair.Before.Triangles).CellData.size(), 2u);
  const nlohmann::json json = result.ToJSON();
  EXPECT_EQ(json["method"], "graph-laplacian");
  EXPECT_EQ(json["resample"], "identity");
  EXPECT_EQ(json["moved_vertices"], 0);
}

} // namespace
