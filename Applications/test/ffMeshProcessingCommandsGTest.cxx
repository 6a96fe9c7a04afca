// `foldfree partition`, `smooth` and `skinslide` in-process: CGAL's closed hand.off bent by this project's
// foldover-free map end to end with the outputs read back, and the bad-input cases (different connectivity, a
// non-manifold mesh, an existing output) exiting non-zero with a message naming the file and no output.
#include "ffCommand.h"
#include "ffMeshProcessingCommands.h"

#include "ffCommandRun.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffLandmarkPairTable.h"
#include "ffMeshSmoothing.h"
#include "ffReportSchemaTesting.h"
#include "ffSurfaceIO.h"
#include "ffTestingHelpers.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>

namespace
{
namespace fs = std::filesystem;
using foldfree::PointMatrix;
using foldfree::testing::CommandRun;

/** Md: M0 under the foldover-free map of the bundled Data/Landmarks/hand-bend.csv (the MeshProcessing tests check
 * that file against the bend it was made from). Returns false if it did not converge. */
bool
BendHand(const PointMatrix<3> & before, PointMatrix<3> & after)
{
  const foldfree::LandmarkPairTable table =
    foldfree::ReadLandmarkPairTable(foldfree::testing::DataPath("Landmarks/hand-bend.csv"));
  const PointMatrix<3> source = table.FixedPoints<3>();
  const PointMatrix<3> target = table.MovingPoints<3>();
  const foldfree::DeformationResult<3> deformation = foldfree::DeformFoldoverFree<3>(before, source, target);
  if (!deformation.Converged || !deformation.LogJacobianDeterminant.allFinite())
  {
    return false;
  }
  after = deformation.Positions;
  return true;
}

nlohmann::json
ReadJSON(const fs::path & path)
{
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

const foldfree::NamedArray *
FindArray(const std::vector<foldfree::NamedArray> & arrays, const std::string & name)
{
  for (const foldfree::NamedArray & array : arrays)
  {
    if (array.Name == name)
    {
      return &array;
    }
  }
  return nullptr;
}

/** M0 (hand.off) and Md (bent by the foldover-free map), written once as .off files shared by the tests. */
class MeshProcessingCommands : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    const std::string hand =
      foldfree::testing::ExtractCGALMesh("hand.off", foldfree::testing::SuiteOutputName("MeshProcessingCommands.hand"));
    if (hand.empty())
    {
      return;
    }
    s_HandInstalled = true;
    const fs::path folder =
      foldfree::testing::TestOutputDirectory(foldfree::testing::SuiteOutputName("MeshProcessingCommands.pair"));
    s_Surface = foldfree::ReadSurface(hand);
    foldfree::TriangleSurface bent = s_Surface;
    if (!BendHand(s_Surface.Vertices, bent.Vertices))
    {
      return;
    }
    s_Before = (folder / "m0.off").string();
    s_After = (folder / "md.off").string();
    foldfree::WriteSurface(s_Before, s_Surface);
    foldfree::WriteSurface(s_After, bent);
  }

  void
  SetUp() override
  {
    if (!s_HandInstalled)
    {
      GTEST_SKIP() << "CGAL's hand.off (Debian libcgal-demo) is not installed";
    }
    ASSERT_FALSE(s_Before.empty()) << "the foldover-free bend of hand.off did not converge";
    m_Folder = foldfree::testing::TestOutputDirectory(std::string("MeshProcessingCommands.") +
                                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }

  static foldfree::TriangleSurface s_Surface;
  static bool s_HandInstalled;
  static std::string s_Before;
  static std::string s_After;
  fs::path m_Folder;
};

foldfree::TriangleSurface MeshProcessingCommands::s_Surface;
bool MeshProcessingCommands::s_HandInstalled = false;
std::string MeshProcessingCommands::s_Before;
std::string MeshProcessingCommands::s_After;

TEST_F(MeshProcessingCommands, PartitionWritesLabelsPerFace)
{
  const fs::path output = m_Folder / "parts.vtp";
  const fs::path report = m_Folder / "report.json";
  const CommandRun run = foldfree::testing::RunCommand(
    foldfree::RunPartitionCommand,
    { "--before", s_Before, "--after", s_After, "--output", output.string(), "--report", report.string() });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  const foldfree::TriangleSurface parts = foldfree::ReadSurface(output.string());
  const Eigen::Index faces = s_Surface.Triangles.rows();
  ASSERT_EQ(parts.Triangles.rows(), faces);
  for (const char * name : { "Region", "Label", "DetA" })
  {
    const foldfree::NamedArray * array = FindArray(parts.CellData, name);
    ASSERT_NE(array, nullptr) << name;
    EXPECT_EQ(array->Values.rows(), faces) << name;
    EXPECT_EQ(array->Values.cols(), 1) << name;
  }
  const Eigen::MatrixXd & label = FindArray(parts.CellData, "Label")->Values;
  std::set<int> labels;
  for (Eigen::Index f = 0; f < faces; ++f)
  {
    labels.insert(int(label(f, 0)));
  }
  EXPECT_TRUE(labels.count(1)) << "a stretch region";
  EXPECT_TRUE(labels.count(-1)) << "a compression region";
  const nlohmann::json json = ReadJSON(report);
  FOLDFREE_EXPECT_REPORT_VALID(report.string());
  EXPECT_EQ(json["inputs"]["before"], s_Before);
  EXPECT_EQ(json["outputs"]["labelled_mesh"], output.string());
  EXPECT_EQ(json["triangles"], faces);
  EXPECT_GE(json["regions"].get<int>(), 2);
  EXPECT_EQ(json["boundary_loops"], 0);
  EXPECT_GT(json["stretch_faces"].get<int>(), 0);
  EXPECT_GT(json["compression_faces"].get<int>(), 0);
  EXPECT_TRUE(json.contains("refinements"));
  EXPECT_TRUE(json.contains("seconds"));
}

TEST_F(MeshProcessingCommands, SmoothImprovesAJitteredHandTangentiallyMoreThanCurvatureFlow)
{
  // Jitter every vertex within its tangent plane by up to 0.3 mean edge lengths: the surface stays, the triangles
  // get skinny.
  foldfree::TriangleSurface jittered = s_Surface;
  const PointMatrix<3> normals = foldfree::AreaWeightedVertexNormals(s_Surface.Vertices, s_Surface.Triangles);
  double edges = 0.0;
  for (Eigen::Index f = 0; f < s_Surface.Triangles.rows(); ++f)
  {
    for (int c = 0; c < 3; ++c)
    {
      edges += (s_Surface.Vertices.row(s_Surface.Triangles(f, c)) -
                s_Surface.Vertices.row(s_Surface.Triangles(f, (c + 1) % 3)))
                 .norm();
    }
  }
  const double meanEdge = edges / double(3 * s_Surface.Triangles.rows());
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (Eigen::Index v = 0; v < jittered.Vertices.rows(); ++v)
  {
    Eigen::RowVector3d d(unit(random), unit(random), unit(random));
    d -= d.dot(normals.row(v)) * normals.row(v);
    jittered.Vertices.row(v) += 0.3 * meanEdge * d;
  }
  const std::string input = (m_Folder / "jittered.off").string();
  foldfree::WriteSurface(input, jittered);
  nlohmann::json reports[2];
  const char * methods[2] = { "tangent", "curvature-flow" };
  for (int m = 0; m < 2; ++m)
  {
    const fs::path output = m_Folder / (std::string(methods[m]) + ".off");
    const fs::path report = m_Folder / (std::string(methods[m]) + ".json");
    const CommandRun run = foldfree::testing::RunCommand(
      foldfree::RunSmoothCommand,
      { "--mesh", input, "--output", output.string(), "--method", methods[m], "--report", report.string() });
    ASSERT_EQ(run.Code, 0) << methods[m] << ": " << run.Err << run.Out;
    const foldfree::TriangleSurface smoothed = foldfree::ReadSurface(output.string());
    EXPECT_EQ(smoothed.Vertices.rows(), jittered.Vertices.rows());
    EXPECT_EQ(smoothed.Triangles, jittered.Triangles);
    reports[m] = ReadJSON(report);
    for (const char * key :
         { "quality_before", "quality_after", "volume_change", "mean_normal_movement", "iteration_count", "seconds" })
    {
      EXPECT_TRUE(reports[m].contains(key)) << methods[m] << ": " << key;
    }
    for (const char * key : { "min_angle_degrees", "share_below_15_degrees", "mean_aspect_ratio", "max_aspect_ratio" })
    {
      EXPECT_TRUE(reports[m]["quality_after"].contains(key)) << methods[m] << ": " << key;
    }
    FOLDFREE_EXPECT_REPORT_VALID(report.string());
    EXPECT_GT(reports[m]["iteration_count"].get<int>(), 0) << methods[m];
    // The report's quality is that of the written mesh.
    EXPECT_NEAR(reports[m]["quality_after"]["min_angle_degrees"].get<double>(),
                foldfree::ComputeTriangleQuality(smoothed.Vertices, smoothed.Triangles).MinimumAngle,
                1e-6);
  }
  const nlohmann::json & tangent = reports[0];
  EXPECT_GT(tangent["quality_after"]["min_angle_degrees"].get<double>(),
            tangent["quality_before"]["min_angle_degrees"].get<double>());
  EXPECT_LT(tangent["quality_after"]["share_below_15_degrees"].get<double>(),
            tangent["quality_before"]["share_below_15_degrees"].get<double>());
  EXPECT_LT(tangent["mean_normal_movement"].get<double>(), reports[1]["mean_normal_movement"].get<double>());
}

TEST_F(MeshProcessingCommands, SkinSlideWritesTheMeshAndTheReport)
{
  for (const char * method : { "graph-laplacian", "linear-interpolation" })
  {
    const fs::path output = m_Folder / (std::string(method) + ".vtp");
    const fs::path report = m_Folder / (std::string(method) + ".json");
    const CommandRun run = foldfree::testing::RunCommand(foldfree::RunSkinSlideCommand,
                                                         { "--before",
                                                           s_Before,
                                                           "--after",
                                                           s_After,
                                                           "--output",
                                                           output.string(),
                                                           "--method",
                                                           method,
                                                           "--report",
                                                           report.string() });
    ASSERT_EQ(run.Code, 0) << method << ": " << run.Err << run.Out;
    const foldfree::TriangleSurface result = foldfree::ReadSurface(output.string());
    EXPECT_EQ(result.Vertices.rows(), s_Surface.Vertices.rows()) << method;
    EXPECT_EQ(result.Triangles, s_Surface.Triangles) << method;
    const nlohmann::json json = ReadJSON(report);
    for (const char * key : { "quality_before",
                              "quality_after",
                              "detail_error",
                              "volume_change",
                              "flipped_faces",
                              "regions",
                              "deformed_faces",
                              "moved_vertices" })
    {
      EXPECT_TRUE(json.contains(key)) << method << ": " << key;
    }
    FOLDFREE_EXPECT_REPORT_VALID(report.string());
    for (const char * step : { "partition", "smoothing", "detail", "total" })
    {
      EXPECT_TRUE(json["seconds"].contains(step)) << method << ": " << step;
    }
    EXPECT_GT(json["moved_vertices"].get<int>(), 0) << method;
    EXPECT_EQ(json["method"], method);
    EXPECT_EQ(json["resample"], "identity");
    EXPECT_EQ(json["resampled_patches"].get<int>(), 0);
  }
  // Ours raises the smallest angle of the deformed faces (measured 2.27 -> 2.79 degrees) and flips nothing.
  const nlohmann::json ours = ReadJSON(m_Folder / "graph-laplacian.json");
  EXPECT_GT(ours["quality_after"]["min_angle_degrees"].get<double>(),
            ours["quality_before"]["min_angle_degrees"].get<double>());
  EXPECT_EQ(ours["flipped_faces"].get<int>(), 0);

  // The thesis' resampling mesh through the unit-square embeddings, on request.
  const fs::path report = m_Folder / "embedding.json";
  const CommandRun run = foldfree::testing::RunCommand(foldfree::RunSkinSlideCommand,
                                                       { "--before",
                                                         s_Before,
                                                         "--after",
                                                         s_After,
                                                         "--output",
                                                         (m_Folder / "embedding.off").string(),
                                                         "--resample",
                                                         "embedding",
                                                         "--report",
                                                         report.string() });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  const nlohmann::json embedded = ReadJSON(report);
  EXPECT_EQ(embedded["resample"], "embedding");
  EXPECT_GT(embedded["resampled_patches"].get<int>(), 0);
  EXPECT_TRUE(embedded["seconds"].contains("resampling"));
}

TEST_F(MeshProcessingCommands, LandmarksMakeMdWithTheFoldoverFreeMap)
{
  const std::string landmarks = foldfree::testing::DataPath("Landmarks/hand-bend.csv");
  const fs::path parts = m_Folder / "parts.vtp";
  const fs::path md = m_Folder / "bent.off";
  const fs::path report = m_Folder / "partition.json";
  const CommandRun run = foldfree::testing::RunCommand(foldfree::RunPartitionCommand,
                                                       { "--before",
                                                         s_Before,
                                                         "--landmarks",
                                                         landmarks,
                                                         "--write-after",
                                                         md.string(),
                                                         "--output",
                                                         parts.string(),
                                                         "--report",
                                                         report.string() });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  // The written Md is the Core map of the vertices computed here independently, with M0's triangles.
  const foldfree::TriangleSurface written = foldfree::ReadSurface(md.string());
  const foldfree::TriangleSurface expected = foldfree::ReadSurface(s_After);
  EXPECT_EQ(written.Triangles, s_Surface.Triangles);
  ASSERT_EQ(written.Vertices.rows(), expected.Vertices.rows());
  EXPECT_LT((written.Vertices - expected.Vertices).cwiseAbs().maxCoeff(), 1e-6);
  const nlohmann::json json = ReadJSON(report);
  ASSERT_TRUE(json.contains("deformation"));
  FOLDFREE_EXPECT_REPORT_VALID(report.string());
  EXPECT_EQ(json["deformation"]["landmarks"].get<int>(), 24);
  EXPECT_GT(json["deformation"]["iteration_count"].get<int>(), 0);
  EXPECT_LT(json["deformation"]["max_residual"].get<double>(), 1e-6);
  EXPECT_GT(json["deformation"]["min_det_j_vertices"].get<double>(), 0.0);
  EXPECT_EQ(json["deformation"]["landmark_file"], landmarks);
  EXPECT_EQ(json["inputs"]["landmarks"], landmarks);
  EXPECT_TRUE(json["inputs"]["after"].is_null());
  EXPECT_EQ(json["outputs"]["after"], md.string());
  EXPECT_GT(json["stretch_faces"].get<int>(), 0);
  EXPECT_GT(json["compression_faces"].get<int>(), 0);

  // --after and --landmarks together, neither, or --write-after without --landmarks: refused, nothing written.
  const std::string out = (m_Folder / "out.vtp").string();
  const std::string extra = (m_Folder / "extra.off").string();
  for (const std::vector<std::string> & args :
       { std::vector<std::string>{
           "--before", s_Before, "--after", s_After, "--landmarks", landmarks, "--output", out },
         std::vector<std::string>{ "--before", s_Before, "--output", out },
         std::vector<std::string>{
           "--before", s_Before, "--after", s_After, "--write-after", extra, "--output", out } })
  {
    const CommandRun bad = foldfree::testing::RunCommand(foldfree::RunSkinSlideCommand, args);
    EXPECT_NE(bad.Code, 0) << bad.Out;
    EXPECT_FALSE(bad.Err.empty());
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(extra));
  }
}

// Each bad input: a non-zero exit, a message naming the file, and no output file at all.
TEST_F(MeshProcessingCommands, BadInputExitsNonZeroWithAMessageAndNoOutput)
{
  const auto write = [&](const std::string & name, const std::string & text)
  {
    std::ofstream(m_Folder / name) << text;
    return (m_Folder / name).string();
  };
  // Three triangles on one edge; a closed tetrahedron (4 vertices, not the hand's).
  const std::string fin =
    write("fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n0.5 0 1\n3 0 1 2\n3 1 0 3\n3 1 0 4\n");
  const std::string tetrahedron =
    write("tetra.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  const std::string existing = write("existing.vtp", "mine\n");
  const std::string out = (m_Folder / "out.vtp").string();
  const std::string report = (m_Folder / "report.json").string();
  struct Case
  {
    std::string Name;
    foldfree::CommandFunction Command;
    std::vector<std::string> Args;
    std::vector<std::string> Expected;
  };
  const std::vector<Case> cases{
    { "partition: different vertex counts",
      foldfree::RunPartitionCommand,
      { "--before", s_Before, "--after", tetrahedron, "--output", out },
      { "different connectivity", "m0.off", "tetra.off" } },
    { "skinslide: different vertex counts",
      foldfree::RunSkinSlideCommand,
      { "--before", tetrahedron, "--after", s_After, "--output", out },
      { "different connectivity", "tetra.off", "md.off" } },
    { "partition: non-manifold",
      foldfree::RunPartitionCommand,
      { "--before", fin, "--after", fin, "--output", out },
      { "fin.off", "non-manifold" } },
    { "smooth: non-manifold",
      foldfree::RunSmoothCommand,
      { "--mesh", fin, "--output", out },
      { "fin.off", "non-manifold" } },
    { "skinslide: non-manifold",
      foldfree::RunSkinSlideCommand,
      { "--before", fin, "--after", fin, "--output", out },
      { "fin.off", "non-manifold" } },
    { "partition: existing output",
      foldfree::RunPartitionCommand,
      { "--before", s_Before, "--after", s_After, "--output", existing },
      { "existing.vtp", "--force" } },
    { "smooth: existing output",
      foldfree::RunSmoothCommand,
      { "--mesh", s_Before, "--output", existing },
      { "existing.vtp", "--force" } },
    { "skinslide: existing output",
      foldfree::RunSkinSlideCommand,
      { "--before", s_Before, "--after", s_After, "--output", existing },
      { "existing.vtp", "--force" } },
  };
  for (const Case & c : cases)
  {
    std::vector<std::string> args = c.Args;
    args.insert(args.end(), { "--report", report });
    const CommandRun run = foldfree::testing::RunCommand(c.Command, args);
    EXPECT_NE(run.Code, 0) << c.Name;
    for (const std::string & expected : c.Expected)
    {
      EXPECT_NE(run.Err.find(expected), std::string::npos) << c.Name << ": '" << expected << "' not in: " << run.Err;
    }
    EXPECT_FALSE(fs::exists(out)) << c.Name << " left out.vtp";
    EXPECT_FALSE(fs::exists(report)) << c.Name << " left report.json";
    std::ifstream kept(existing);
    std::string content;
    std::getline(kept, content);
    EXPECT_EQ(content, "mine") << c.Name;
    for (const auto & entry : fs::directory_iterator(m_Folder))
    {
      EXPECT_EQ(entry.path().filename().string().rfind(".foldfree-partial", 0), std::string::npos)
        << c.Name << ": " << entry.path();
    }
  }
}

TEST(MeshProcessingCommandsHelp, ExplainsEveryOption)
{
  struct Help
  {
    foldfree::CommandFunction Command;
    std::vector<const char *> Options;
  };
  const std::vector<Help> helps{
    { foldfree::RunPartitionCommand,
      { "--before",
        "--after",
        "--landmarks",
        "--write-after",
        "--output",
        "--report",
        "--stop-ratio",
        "--min-region-faces",
        "--band",
        "--refinement-rings",
        "--force",
        "Region",
        "Label",
        "DetA" } },
    { foldfree::RunSmoothCommand,
      { "--mesh",
        "--output",
        "--method",
        "--iterations",
        "--lambda",
        "--quality-guard",
        "--report",
        "--force",
        "curvature-flow" } },
    { foldfree::RunSkinSlideCommand,
      { "--before",
        "--after",
        "--output",
        "--method",
        "--smoothing-iterations",
        "--landmarks",
        "--write-after",
        "--regions-together",
        "--resample",
        "--full-detail",
        "embedding",
        "--report",
        "--force",
        "graph-laplacian",
        "linear-interpolation" } },
  };
  for (const Help & help : helps)
  {
    const CommandRun run = foldfree::testing::RunCommand(help.Command, { "--help" });
    EXPECT_EQ(run.Code, 0);
    for (const char * option : help.Options)
    {
      EXPECT_NE(run.Out.find(option), std::string::npos) << option << " not in:\n" << run.Out;
    }
  }
}
} // namespace
