// `foldfree tetwarp` in-process: real meshes end to end (femur.off from libcgal-demo, an AAL label region from
// mricron-data), the report, coordinate conventions, and the bad-input cases of DESIGN.md.
#include "ffCommand.h"
#include "ffTetWarpCommand.h"

#include "ffCommandRun.h"
#include "ffLandmarkPairTable.h"
#include "ffReportSchemaTesting.h"
#include "ffSurfaceChecks.h"
#include "ffSurfaceIO.h"
#include "ffTestingHelpers.h"
#include "ffTetrahedralMeshIO.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

namespace
{
namespace fs = std::filesystem;
using foldfree::testing::CommandRun;

CommandRun
RunTetWarp(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunTetWarpCommand, args);
}

nlohmann::json
ReadJSON(const fs::path & path)
{
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

/** Landmarks that bend a long shape: vertices in the lowest tenth along its longest axis stay, those in the highest
 * tenth turn by `degrees` about an axis perpendicular to it through the centre. */
foldfree::LandmarkPairTable
BendLandmarks(const foldfree::PointMatrix<3> & vertices, double degrees, int perEnd = 6)
{
  const Eigen::RowVector3d lower = vertices.colwise().minCoeff();
  const Eigen::RowVector3d upper = vertices.colwise().maxCoeff();
  Eigen::Index axis = 0;
  (upper - lower).maxCoeff(&axis);
  const Eigen::RowVector3d centre = 0.5 * (lower + upper);
  const double length = upper(axis) - lower(axis);
  const Eigen::Index across = (axis + 1) % 3;
  const Eigen::Index rotationAxis = (axis + 2) % 3;
  std::vector<Eigen::Index> low;
  std::vector<Eigen::Index> high;
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
  {
    if (vertices(v, axis) < lower(axis) + 0.1 * length)
    {
      low.push_back(v);
    }
    else if (vertices(v, axis) > upper(axis) - 0.1 * length)
    {
      high.push_back(v);
    }
  }
  // Well spread: from each end, the vertices extreme along +-across and +-rotationAxis, and the two ends of the axis.
  const auto spread = [&](const std::vector<Eigen::Index> & candidates)
  {
    std::vector<Eigen::Index> chosen;
    const Eigen::Index directions[3] = { axis, across, rotationAxis };
    for (Eigen::Index d : directions)
    {
      for (double sign : { -1.0, 1.0 })
      {
        const Eigen::Index best = *std::max_element(candidates.begin(),
                                                    candidates.end(),
                                                    [&](Eigen::Index a, Eigen::Index b)
                                                    { return sign * vertices(a, d) < sign * vertices(b, d); });
        if (std::find(chosen.begin(), chosen.end(), best) == chosen.end() && int(chosen.size()) < perEnd)
        {
          chosen.push_back(best);
        }
      }
    }
    return chosen;
  };
  const std::vector<Eigen::Index> fixed = spread(low);
  const std::vector<Eigen::Index> moved = spread(high);
  const double angle = degrees * M_PI / 180.0;
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(rotationAxis)).toRotationMatrix();
  foldfree::LandmarkPairTable table;
  table.Dimension = 3;
  table.Fixed.resize(Eigen::Index(fixed.size() + moved.size()), 3);
  table.Moving.resizeLike(table.Fixed);
  Eigen::Index row = 0;
  for (Eigen::Index v : fixed)
  {
    table.Fixed.row(row) = vertices.row(v);
    table.Moving.row(row) = vertices.row(v);
    ++row;
  }
  for (Eigen::Index v : moved)
  {
    table.Fixed.row(row) = vertices.row(v);
    table.Moving.row(row) = (rotation * (vertices.row(v) - centre).transpose()).transpose() + centre;
    ++row;
  }
  table.Labels.assign(std::size_t(row), "");
  return table;
}

void
WriteText(const fs::path & path, const std::string & text)
{
  std::ofstream(path) << text;
}

// An axis-aligned cube [0, 10]^3 as OFF, outward triangles; `dropLast` leaves a hole.
std::string
CubeOFF(bool dropLast = false)
{
  std::string text = "OFF\n8 " + std::string(dropLast ? "11" : "12") + " 0\n";
  for (int k = 0; k < 8; ++k)
  {
    text += std::to_string(10 * (k & 1)) + " " + std::to_string(10 * ((k >> 1) & 1)) + " " +
            std::to_string(10 * ((k >> 2) & 1)) + "\n";
  }
  const int faces[12][3] = { { 0, 2, 1 }, { 1, 2, 3 }, { 4, 5, 6 }, { 5, 7, 6 }, { 0, 1, 4 }, { 1, 5, 4 },
                             { 2, 6, 3 }, { 3, 6, 7 }, { 0, 4, 2 }, { 2, 4, 6 }, { 1, 3, 5 }, { 3, 7, 5 } };
  for (int f = 0; f < (dropLast ? 11 : 12); ++f)
  {
    text +=
      "3 " + std::to_string(faces[f][0]) + " " + std::to_string(faces[f][1]) + " " + std::to_string(faces[f][2]) + "\n";
  }
  return text;
}

// Corners held still and the centre pushed: a valid landmark set for the cube.
std::string
CubeLandmarksCSV(int count = 5)
{
  std::string text = "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n";
  const double corners[4][3] = { { 0, 0, 0 }, { 10, 0, 0 }, { 0, 10, 0 }, { 0, 0, 10 } };
  for (int k = 0; k < std::min(count, 4); ++k)
  {
    text += std::to_string(corners[k][0]) + "," + std::to_string(corners[k][1]) + "," + std::to_string(corners[k][2]) +
            "," + std::to_string(corners[k][0]) + "," + std::to_string(corners[k][1]) + "," +
            std::to_string(corners[k][2]) + "\n";
  }
  if (count > 4)
  {
    text += "5,5,5,6,5.5,5\n";
  }
  return text;
}

bool
NoEntries(const fs::path & directory, const std::vector<std::string> & keep)
{
  for (const auto & entry : fs::directory_iterator(directory))
  {
    if (std::find(keep.begin(), keep.end(), entry.path().filename().string()) == keep.end())
    {
      ADD_FAILURE() << "unexpected file left: " << entry.path();
      return false;
    }
  }
  return true;
}

class TetWarpFemur : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    s_Femur = new std::string(
      foldfree::testing::ExtractCGALMesh("femur.off", foldfree::testing::SuiteOutputName("TetWarpFemur")));
    s_Directory =
      new fs::path(foldfree::testing::TestOutputDirectory(foldfree::testing::SuiteOutputName("TetWarpFemurOutputs")));
  }
  static void
  TearDownTestSuite()
  {
    delete s_Directory;
    delete s_Femur;
  }
  void
  SetUp() override
  {
    if (s_Femur->empty())
    {
      GTEST_SKIP() << "femur.off not found: install the Debian package libcgal-demo";
    }
  }
  static fs::path * s_Directory;
  static std::string * s_Femur;
};
fs::path * TetWarpFemur::s_Directory = nullptr;
std::string * TetWarpFemur::s_Femur = nullptr;

TEST_F(TetWarpFemur, BentByLandmarksWithoutInvertingATetrahedron)
{
  const foldfree::TriangleSurface surface = foldfree::ReadSurface(*s_Femur);
  const fs::path landmarks = *s_Directory / "femur-bend.csv";
  foldfree::WriteLandmarkPairTable(landmarks.string(), BendLandmarks(surface.Vertices, 30.0));
  const fs::path output = *s_Directory / "femur-bent.vtu";
  const fs::path surfaces = *s_Directory / "femur-bent.vtp";
  const fs::path tetrahedralization = *s_Directory / "femur-tets.vtu";
  const fs::path oneShot = *s_Directory / "femur-one-shot.vtu";
  const fs::path report = *s_Directory / "femur-report.json";
  const CommandRun run = RunTetWarp({ "--mesh",
                                      *s_Femur,
                                      "--landmarks",
                                      landmarks.string(),
                                      "--output",
                                      output.string(),
                                      "--surfaces",
                                      surfaces.string(),
                                      "--tetrahedralization",
                                      tetrahedralization.string(),
                                      "--compare-one-shot",
                                      "--one-shot-output",
                                      oneShot.string(),
                                      "--report",
                                      report.string(),
                                      "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  std::cout << run.Out;

  const nlohmann::json json = ReadJSON(report);
  FOLDFREE_EXPECT_REPORT_VALID(report.string());
  EXPECT_EQ(json["quality"]["folded"].get<long>(), 0);
  EXPECT_EQ(json["quality"]["element"], "tetrahedron");
  EXPECT_EQ(json["quality"]["elements"].get<long>(), json["mesh"]["tetrahedra"].get<long>());
  EXPECT_EQ(json["solve"]["unit"], "model");
  EXPECT_TRUE(json["solve"]["converged"].get<bool>());
  EXPECT_GT(json["solve"]["iteration_count"].get<int>(), 0);
  EXPECT_EQ(json["solve"]["iterations"].size(), json["solve"]["iteration_count"].get<std::size_t>());
  EXPECT_LT(json["constraints"]["max_residual"].get<double>(), json["solve"]["tolerance"].get<double>());
  EXPECT_GT(json["min_volume_ratio"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(json["quality"]["min_det_j"].get<double>(), json["min_volume_ratio"].get<double>());
  EXPECT_EQ(json["boundary_self_intersecting_pairs"].get<long>(), 0);
  EXPECT_FALSE(json["baselines"]["one_shot"].is_null());
  EXPECT_NE(json["tetgen"]["switches"].get<std::string>().find('q'), std::string::npos);

  // Independently of the report: the written meshes.
  const foldfree::TetrahedralMesh before = foldfree::ReadTetrahedralMesh(tetrahedralization.string());
  const foldfree::TetrahedralMesh after = foldfree::ReadTetrahedralMesh(output.string());
  ASSERT_EQ(after.Vertices.rows(), before.Vertices.rows());
  EXPECT_EQ(after.Tetrahedra, before.Tetrahedra) << "connectivity changed";
  EXPECT_EQ(json["mesh"]["tetrahedra"].get<long>(), long(before.Tetrahedra.rows()));
  EXPECT_GT((foldfree::SignedVolumes(after.Vertices, after.Tetrahedra).array() > 0.0).count(), 0);
  EXPECT_EQ((foldfree::SignedVolumes(after.Vertices, after.Tetrahedra).array() <= 0.0).count(), 0);
  // The tetrahedralization keeps the surface: its volume is the femur's.
  EXPECT_NEAR(
    foldfree::SignedVolumes(before.Vertices, before.Tetrahedra).sum() / foldfree::SignedVolume(surface), 1.0, 1e-6);
  // The landmarks moved where they were asked to: each source vertex of the surface is a mesh vertex, and its
  // deformed position is the target.
  const foldfree::LandmarkPairTable table = foldfree::ReadLandmarkPairTable(landmarks.string());
  for (Eigen::Index k = 0; k < table.Fixed.rows(); ++k)
  {
    Eigen::Index nearest = 0;
    const double distance = (before.Vertices.rowwise() - table.Fixed.row(k)).rowwise().norm().minCoeff(&nearest);
    ASSERT_LT(distance, 1e-9) << "landmark " << k << " is a surface vertex, so TetGen kept it";
    EXPECT_LT((after.Vertices.row(nearest) - table.Moving.row(k)).norm(), json["solve"]["tolerance"].get<double>());
  }
  // The deformed boundary: closed, and it does not cut through itself.
  const foldfree::TriangleSurface boundary = foldfree::ReadSurface(surfaces.string());
  const foldfree::SurfaceCheckReport check = foldfree::CheckSurface(boundary);
  EXPECT_TRUE(check.Closed);
  EXPECT_EQ(check.SelfIntersectingPairs, 0);
  EXPECT_EQ(check.EulerCharacteristic, foldfree::CheckSurface(surface, false).EulerCharacteristic);
  // Reported as measured.
  std::cout << "femur: " << before.Vertices.rows() << " vertices, " << before.Tetrahedra.rows()
            << " tetrahedra, TetGen " << json["tetgen"]["seconds"] << " s, deform " << json["seconds"]["deform"]
            << " s, " << json["solve"]["iteration_count"] << " iterations, one-shot inverted "
            << json["baselines"]["one_shot"]["quality"]["folded"] << "\n";
}

TEST_F(TetWarpFemur, ReadsItsOwnTetrahedralizationAndRASFiles)
{
  const foldfree::TriangleSurface surface = foldfree::ReadSurface(*s_Femur);
  const fs::path landmarks = *s_Directory / "femur-bend-10.csv";
  foldfree::WriteLandmarkPairTable(landmarks.string(), BendLandmarks(surface.Vertices, 10.0));
  const fs::path tets = *s_Directory / "femur-tets-lps.vtu";
  const fs::path first = *s_Directory / "femur-first.vtu";
  ASSERT_EQ(RunTetWarp({ "--mesh",
                         *s_Femur,
                         "--landmarks",
                         landmarks.string(),
                         "--output",
                         first.string(),
                         "--tetrahedralization",
                         tets.string(),
                         "--quiet" })
              .Code,
            0);
  // The same mesh given as .vtu deforms the same way.
  const fs::path second = *s_Directory / "femur-second.vtu";
  const CommandRun again =
    RunTetWarp({ "--mesh", tets.string(), "--landmarks", landmarks.string(), "--output", second.string(), "--quiet" });
  ASSERT_EQ(again.Code, 0) << again.Err;
  const foldfree::TetrahedralMesh a = foldfree::ReadTetrahedralMesh(first.string());
  const foldfree::TetrahedralMesh b = foldfree::ReadTetrahedralMesh(second.string());
  EXPECT_LT((a.Vertices - b.Vertices).cwiseAbs().maxCoeff(), 1e-12 * a.Vertices.cwiseAbs().maxCoeff());

  // The mesh file in RAS (x and y negated), the landmarks still LPS: the output is the LPS result in RAS.
  foldfree::TetrahedralMesh ras = foldfree::ReadTetrahedralMesh(tets.string());
  ras.Vertices.col(0) *= -1.0;
  ras.Vertices.col(1) *= -1.0;
  const fs::path rasTets = *s_Directory / "femur-tets-ras.vtu";
  foldfree::WriteTetrahedralMesh(rasTets.string(), ras);
  const fs::path rasOutput = *s_Directory / "femur-ras-output.vtu";
  const CommandRun rasRun = RunTetWarp({ "--mesh",
                                         rasTets.string(),
                                         "--mesh-coordinates",
                                         "RAS",
                                         "--landmarks",
                                         landmarks.string(),
                                         "--output",
                                         rasOutput.string(),
                                         "--quiet" });
  ASSERT_EQ(rasRun.Code, 0) << rasRun.Err;
  foldfree::TetrahedralMesh c = foldfree::ReadTetrahedralMesh(rasOutput.string());
  c.Vertices.col(0) *= -1.0;
  c.Vertices.col(1) *= -1.0;
  EXPECT_LT((a.Vertices - c.Vertices).cwiseAbs().maxCoeff(), 1e-9 * a.Vertices.cwiseAbs().maxCoeff());
}

TEST(TetWarpLabelImage, AALPrecentralRegionTetrahedralizedAndPushed)
{
  const std::string atlas = foldfree::testing::PackageFile("mricron-data", "aal.nii.gz");
  if (atlas.empty())
  {
    GTEST_SKIP() << "aal.nii.gz not found: install the Debian package mricron-data";
  }
  const fs::path directory = foldfree::testing::TestOutputDirectory("TetWarpLabelImage");
  // Precentral_L is image value 1 (aal.nii.txt). Four far points hold still; a point in the gyrus (RAS about
  // (-39, -6, 51), LPS (39, 6, 51)) moves 4 mm outward.
  const fs::path landmarks = directory / "push.csv";
  WriteText(landmarks,
            "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n"
            "100,100,-60,100,100,-60\n-100,100,-60,-100,100,-60\n0,-120,-60,0,-120,-60\n0,0,120,0,0,120\n"
            "39,6,51,42,6,54\n");
  const fs::path output = directory / "precentral.vtu";
  const fs::path report = directory / "precentral.json";
  const CommandRun run = RunTetWarp({ "--label-image",
                                      atlas,
                                      "--label",
                                      "1",
                                      "--landmarks",
                                      landmarks.string(),
                                      "--output",
                                      output.string(),
                                      "--report",
                                      report.string(),
                                      "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  const nlohmann::json json = ReadJSON(report);
  FOLDFREE_EXPECT_REPORT_VALID(report.string());
  EXPECT_EQ(json["quality"]["folded"].get<long>(), 0);
  EXPECT_EQ(json["solve"]["unit"], "mm") << "a label image is in mm";
  EXPECT_GT(json["mesh"]["tetrahedra"].get<long>(), 1000);
  EXPECT_LT(json["constraints"]["max_residual"].get<double>(), json["solve"]["tolerance"].get<double>());
  EXPECT_EQ(json["inputs"]["label_image"], atlas);
  // The region lies where the atlas puts it, in LPS: x > 0 (left), within the brain.
  const foldfree::TetrahedralMesh mesh = foldfree::ReadTetrahedralMesh(output.string());
  EXPECT_GT(mesh.Vertices.col(0).mean(), 10.0);
  EXPECT_LT(mesh.Vertices.col(0).maxCoeff(), 80.0);
}

// ---- bad input: a clear message naming the file or option, a non-zero exit, and no output files

class TetWarpBadInput : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Directory = foldfree::testing::TestOutputDirectory(
      std::string("TetWarpBadInput_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    WriteText(m_Directory / "cube.off", CubeOFF());
    WriteText(m_Directory / "pairs.csv", CubeLandmarksCSV());
  }
  std::string
  Path(const std::string & name) const
  {
    return (m_Directory / name).string();
  }
  /** --mesh `mesh` --landmarks `landmarks` --output out.vtu, then `extra`. */
  std::vector<std::string>
  Args(const std::string & mesh, const std::string & landmarks, const std::vector<std::string> & extra = {}) const
  {
    std::vector<std::string> args{ "--mesh", Path(mesh), "--landmarks", Path(landmarks), "--output", Path("out.vtu") };
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  fs::path m_Directory;
};

TEST_F(TetWarpBadInput, TheCubeItselfWorks)
{
  const CommandRun run = RunTetWarp(Args("cube.off", "pairs.csv", { "-q" }));
  ASSERT_EQ(run.Code, 0) << run.Err;
  const foldfree::TetrahedralMesh mesh = foldfree::ReadTetrahedralMesh(Path("out.vtu"));
  // Four corners fixed, the centre moved by (1, 0.5, 0): corners stay exactly, up to the tolerance.
  Eigen::Index corner = 0;
  EXPECT_LT(mesh.Vertices.rowwise().norm().minCoeff(&corner), 1e-6);
}

// Out-of-range and non-finite numbers are usage errors naming the option (a negative tolerance used to fall back to
// the default silently, and NaN passed every range check).
TEST_F(TetWarpBadInput, OutOfRangeAndNonFiniteNumbersAreRefused)
{
  for (const std::vector<std::string> & extra : std::vector<std::vector<std::string>>{ { "--tolerance", "-1" },
                                                                                       { "--tolerance", "0" },
                                                                                       { "--tolerance", "nan" },
                                                                                       { "--tolerance", "inf" },
                                                                                       { "--safety-factor", "nan" },
                                                                                       { "--safety-factor", "1.5" },
                                                                                       { "--max-iterations", "0" },
                                                                                       { "--max-volume", "-1" },
                                                                                       { "--max-volume", "nan" } })
  {
    const CommandRun run = RunTetWarp(Args("cube.off", "pairs.csv", extra));
    EXPECT_EQ(run.Code, foldfree::ExitUsage) << extra[0] << " " << extra[1] << ": " << run.Err;
    EXPECT_NE(run.Err.find(extra[0]), std::string::npos) << run.Err;
    EXPECT_TRUE(NoEntries(m_Directory, { "cube.off", "pairs.csv" }));
  }
}

TEST_F(TetWarpBadInput, MissingMeshFile)
{
  const CommandRun run = RunTetWarp(Args("absent.off", "pairs.csv"));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("absent.off"), std::string::npos) << run.Err;
  EXPECT_TRUE(NoEntries(m_Directory, { "cube.off", "pairs.csv" }));
}

TEST_F(TetWarpBadInput, OpenSurfaceIsRefusedNamingTheFile)
{
  WriteText(m_Directory / "open.off", CubeOFF(true));
  const CommandRun run = RunTetWarp(Args("open.off", "pairs.csv", { "--report", Path("report.json") }));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("open.off"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find("not closed"), std::string::npos) << run.Err;
  EXPECT_TRUE(NoEntries(m_Directory, { "cube.off", "pairs.csv", "open.off" }));
}

TEST_F(TetWarpBadInput, SelfIntersectingSurfaceIsRefused)
{
  // The cube and a copy shifted by (5, 5, 5) in one file: they cut through each other.
  std::string text = "OFF\n16 24 0\n";
  for (int copy = 0; copy < 2; ++copy)
  {
    for (int k = 0; k < 8; ++k)
    {
      text += std::to_string(10 * (k & 1) + 5 * copy) + " " + std::to_string(10 * ((k >> 1) & 1) + 5 * copy) + " " +
              std::to_string(10 * ((k >> 2) & 1) + 5 * copy) + "\n";
    }
  }
  const std::string cube = CubeOFF();
  std::istringstream lines(cube.substr(cube.find("3 ")));
  std::vector<std::array<int, 3>> faces;
  for (int n, a, b, c; lines >> n >> a >> b >> c;)
  {
    faces.push_back({ { a, b, c } });
  }
  for (int copy = 0; copy < 2; ++copy)
  {
    for (const auto & f : faces)
    {
      text += "3 " + std::to_string(f[0] + 8 * copy) + " " + std::to_string(f[1] + 8 * copy) + " " +
              std::to_string(f[2] + 8 * copy) + "\n";
    }
  }
  WriteText(m_Directory / "two.off", text);
  const CommandRun run = RunTetWarp(Args("two.off", "pairs.csv"));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("intersect"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(Path("out.vtu")));
}

TEST_F(TetWarpBadInput, LandmarkCountMismatch)
{
  WriteText(m_Directory / "fixed.csv", "x,y,z\n0,0,0\n10,0,0\n0,10,0\n0,0,10\n");
  WriteText(m_Directory / "moving.csv", "x,y,z\n0,0,0\n10,0,0\n0,10,0\n");
  const CommandRun run = RunTetWarp({ "--mesh",
                                      Path("cube.off"),
                                      "--fixed-landmarks",
                                      Path("fixed.csv"),
                                      "--moving-landmarks",
                                      Path("moving.csv"),
                                      "--output",
                                      Path("out.vtu") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("moving.csv"), std::string::npos) << run.Err;
  EXPECT_EQ(run.Err.find("deprecated"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(Path("out.vtu")));
}

// ITK's Fixed/Moving vocabulary (issue 18): --fixed-landmarks are where mesh points are, --moving-landmarks where they
// go, exactly as the fixed_* and moving_* columns of a pair CSV.
class TetWarpLandmarkFiles : public TetWarpBadInput
{
protected:
  void
  SetUp() override
  {
    TetWarpBadInput::SetUp();
    // CubeLandmarksCSV() as two point files: the corners held, (5, 5, 5) moved to (6, 5.5, 5).
    const std::string corners = "x,y,z\n0,0,0\n10,0,0\n0,10,0\n0,0,10\n";
    WriteText(m_Directory / "fixed.csv", corners + "5,5,5\n");
    WriteText(m_Directory / "moving.csv", corners + "6,5.5,5\n");
  }
  /** --mesh cube.off `landmarkArgs` --output `output` -q. */
  CommandRun
  Run(const std::vector<std::string> & landmarkArgs, const std::string & output, std::vector<std::string> extra = {})
  {
    std::vector<std::string> args{ "--mesh", Path("cube.off") };
    args.insert(args.end(), landmarkArgs.begin(), landmarkArgs.end());
    args.insert(args.end(), { "--output", Path(output), "-q" });
    args.insert(args.end(), extra.begin(), extra.end());
    return RunTetWarp(args);
  }
  /** max |a - b| over the vertices of two meshes of the same tetrahedralization. */
  double
  LargestVertexDifference(const std::string & a, const std::string & b) const
  {
    const foldfree::TetrahedralMesh first = foldfree::ReadTetrahedralMesh(Path(a));
    const foldfree::TetrahedralMesh second = foldfree::ReadTetrahedralMesh(Path(b));
    EXPECT_EQ(first.Vertices.rows(), second.Vertices.rows());
    if (first.Vertices.rows() != second.Vertices.rows())
    {
      return INFINITY;
    }
    return (first.Vertices - second.Vertices).cwiseAbs().maxCoeff();
  }
};

TEST_F(TetWarpLandmarkFiles, FixedAndMovingLandmarksMapAsThePairColumnsDo)
{
  const CommandRun pairs = Run({ "--landmarks", Path("pairs.csv") }, "pairs.vtu");
  ASSERT_EQ(pairs.Code, 0) << pairs.Err;
  const CommandRun files = Run({ "--fixed-landmarks", Path("fixed.csv"), "--moving-landmarks", Path("moving.csv") },
                               "files.vtu",
                               { "--report", Path("report.json") });
  ASSERT_EQ(files.Code, 0) << files.Err;
  EXPECT_EQ(files.Err.find("deprecated"), std::string::npos) << files.Err;
  // Same landmarks, same direction (a swap would move (6, 5.5, 5) back to (5, 5, 5) instead).
  EXPECT_LE(LargestVertexDifference("pairs.vtu", "files.vtu"), 1e-12);
  const nlohmann::json report = ReadJSON(m_Directory / "report.json");
  EXPECT_EQ(report["inputs"]["landmarks"], nlohmann::json({ Path("fixed.csv"), Path("moving.csv") })) << report.dump();
  EXPECT_EQ(report["constraints"]["count"], 5);
  EXPECT_EQ(report["constraints"]["residuals"].size(), 5u);
  EXPECT_FALSE(report.contains("baselines")) << "the one-shot baseline runs only when asked";
  FOLDFREE_EXPECT_REPORT_VALID((m_Directory / "report.json").string());
}

// The spellings before 0.2 still work for one release, each with one line on stderr naming its replacement.
TEST_F(TetWarpLandmarkFiles, DeprecatedSourceAndTargetOptionsStillWorkAndSaySo)
{
  ASSERT_EQ(Run({ "--fixed-landmarks", Path("fixed.csv"), "--moving-landmarks", Path("moving.csv") }, "new.vtu").Code,
            0);
  const CommandRun old = Run({ "--source-landmarks", Path("fixed.csv"), "--target-landmarks", Path("moving.csv") },
                             "old.vtu",
                             { "--pair-by-order" });
  ASSERT_EQ(old.Code, 0) << old.Err;
  EXPECT_NE(old.Err.find("foldfree tetwarp: --source-landmarks is deprecated, use --fixed-landmarks (it will be "
                         "removed after 0.2)\n"),
            std::string::npos)
    << old.Err;
  EXPECT_NE(old.Err.find("foldfree tetwarp: --target-landmarks is deprecated, use --moving-landmarks (it will be "
                         "removed after 0.2)\n"),
            std::string::npos)
    << old.Err;
  EXPECT_LE(LargestVertexDifference("new.vtu", "old.vtu"), 1e-12);

  // One old spelling with one new one is fine too: only the old one is named.
  const CommandRun mixed =
    Run({ "--fixed-landmarks", Path("fixed.csv"), "--target-landmarks", Path("moving.csv") }, "mixed.vtu");
  ASSERT_EQ(mixed.Code, 0) << mixed.Err;
  EXPECT_NE(mixed.Err.find("--target-landmarks is deprecated, use --moving-landmarks"), std::string::npos) << mixed.Err;
  EXPECT_EQ(mixed.Err.find("--source-landmarks"), std::string::npos) << mixed.Err;
  EXPECT_LE(LargestVertexDifference("new.vtu", "mixed.vtu"), 1e-12);
}

TEST_F(TetWarpLandmarkFiles, BothSpellingsOfOneOptionAreAUsageError)
{
  const std::vector<std::string> keep{ "cube.off", "pairs.csv", "fixed.csv", "moving.csv" };
  CommandRun run = Run({ "--fixed-landmarks",
                         Path("fixed.csv"),
                         "--source-landmarks",
                         Path("fixed.csv"),
                         "--moving-landmarks",
                         Path("moving.csv") },
                       "out.vtu");
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("--source-landmarks is the deprecated spelling of --fixed-landmarks; give only "
                         "--fixed-landmarks"),
            std::string::npos)
    << run.Err;
  EXPECT_TRUE(NoEntries(m_Directory, keep));
  run = Run({ "--fixed-landmarks",
              Path("fixed.csv"),
              "--moving-landmarks",
              Path("moving.csv"),
              "--target-landmarks",
              Path("moving.csv") },
            "out.vtu");
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("--target-landmarks is the deprecated spelling of --moving-landmarks; give only "
                         "--moving-landmarks"),
            std::string::npos)
    << run.Err;
  EXPECT_TRUE(NoEntries(m_Directory, keep));
}

TEST_F(TetWarpLandmarkFiles, HalfAPairOfFilesIsAUsageError)
{
  // Whichever spelling gives the half, the message names the current options.
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
    { { "--fixed-landmarks", Path("fixed.csv") }, "--fixed-landmarks requires --moving-landmarks" },
    { { "--source-landmarks", Path("fixed.csv") }, "--fixed-landmarks requires --moving-landmarks" },
    { { "--moving-landmarks", Path("moving.csv") }, "--moving-landmarks requires --fixed-landmarks" },
    { { "--target-landmarks", Path("moving.csv") }, "--moving-landmarks requires --fixed-landmarks" },
    { { "--landmarks", Path("pairs.csv"), "--fixed-landmarks", Path("fixed.csv") }, "--fixed-landmarks" },
    { { "--landmarks", Path("pairs.csv"), "--target-landmarks", Path("moving.csv") },
      "--landmarks excludes --target-landmarks" },
    { { "--landmarks", Path("pairs.csv"), "--pair-by-order" }, "--pair-by-order requires --fixed-landmarks" }
  };
  for (const auto & [landmarks, expected] : cases)
  {
    const CommandRun run = Run(landmarks, "out.vtu");
    EXPECT_EQ(run.Code, foldfree::ExitUsage) << expected << ": " << run.Err;
    EXPECT_NE(run.Err.find(expected), std::string::npos) << run.Err;
  }
  EXPECT_TRUE(NoEntries(m_Directory, { "cube.off", "pairs.csv", "fixed.csv", "moving.csv" }));
}

TEST_F(TetWarpBadInput, CoincidentLandmarks)
{
  WriteText(m_Directory / "same.csv",
            "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n0,0,0,0,0,0\n10,0,0,10,0,0\n0,10,0,0,10,0\n"
            "0,0,10,0,0,10\n0,0,10,1,1,9\n");
  const CommandRun run = RunTetWarp(Args("cube.off", "same.csv"));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("coincid"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(Path("out.vtu")));
}

TEST_F(TetWarpBadInput, ExistingOutputIsNotOverwrittenWithoutForce)
{
  WriteText(m_Directory / "out.vtu", "mine");
  const CommandRun run = RunTetWarp(Args("cube.off", "pairs.csv"));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("--force"), std::string::npos) << run.Err;
  EXPECT_EQ(foldfree::testing::ReadText(m_Directory / "out.vtu"), "mine");
  EXPECT_EQ(RunTetWarp(Args("cube.off", "pairs.csv", { "-f", "-q" })).Code, 0);
  EXPECT_NE(foldfree::testing::ReadText(m_Directory / "out.vtu"), "mine");
}

TEST_F(TetWarpBadInput, WrongOutputExtensionsBeforeAnyWork)
{
  CommandRun run =
    RunTetWarp({ "--mesh", Path("cube.off"), "--landmarks", Path("pairs.csv"), "--output", Path("out.stl") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find(".vtu"), std::string::npos) << run.Err;
  run = RunTetWarp(Args("cube.off", "pairs.csv", { "--surfaces", Path("walls.nii") }));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("--surfaces"), std::string::npos) << run.Err;
  EXPECT_TRUE(NoEntries(m_Directory, { "cube.off", "pairs.csv" }));
}

TEST_F(TetWarpBadInput, UnwritableOutputFolderLeavesNothing)
{
  const CommandRun run = RunTetWarp(Args("cube.off", "pairs.csv", { "--report", Path("missing/report.json") }));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("report.json"), std::string::npos) << run.Err;
  EXPECT_TRUE(NoEntries(m_Directory, { "cube.off", "pairs.csv" }));
}

TEST_F(TetWarpBadInput, InvalidKernelAndTetGenSwitches)
{
  CommandRun run = RunTetWarp(Args("cube.off", "pairs.csv", { "-k", "gaussian:-1" }));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("--kernel"), std::string::npos) << run.Err;
  run = RunTetWarp(Args("cube.off", "pairs.csv", { "--radius-edge-ratio", "0.5" }));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("1.1"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(Path("out.vtu")));
}

TEST_F(TetWarpBadInput, NonTetrahedralVTU)
{
  WriteText(m_Directory / "hex.vtu",
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "<UnstructuredGrid><Piece NumberOfPoints=\"8\" NumberOfCells=\"1\">\n"
            "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
            "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1</DataArray></Points>\n"
            "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 4 5 6 7</DataArray>\n"
            "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">8</DataArray>\n"
            "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">12</DataArray></Cells>\n"
            "</Piece></UnstructuredGrid></VTKFile>\n");
  const CommandRun run = RunTetWarp(Args("hex.vtu", "pairs.csv"));
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("hex.vtu"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find("not a tetrahedron"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(Path("out.vtu")));
}

TEST_F(TetWarpBadInput, UsageErrorsAndHelp)
{
  EXPECT_EQ(RunTetWarp({ "--landmarks", Path("pairs.csv"), "--output", Path("out.vtu") }).Code, foldfree::ExitUsage);
  EXPECT_EQ(RunTetWarp({ "--mesh", Path("cube.off"), "--output", Path("out.vtu") }).Code, foldfree::ExitUsage);
  EXPECT_EQ(RunTetWarp({ "--mesh", Path("cube.off"), "--landmarks", Path("pairs.csv") }).Code, foldfree::ExitUsage);
  EXPECT_EQ(RunTetWarp(Args("cube.off", "pairs.csv", { "--domain", "inside-out" })).Code, foldfree::ExitUsage);
  const CommandRun help = RunTetWarp({ "--help" });
  EXPECT_EQ(help.Code, 0);
  for (const char * option : { "--mesh",
                               "--label-image",
                               "--label",
                               "--smooth",
                               "--mesh-coordinates",
                               "--landmarks",
                               "--fixed-landmarks",
                               "--moving-landmarks",
                               "--output",
                               "--surfaces",
                               "--tetrahedralization",
                               "--report",
                               "--kernel",
                               "--tolerance",
                               "--safety-factor",
                               "--max-iterations",
                               "--no-reroute",
                               "--pair-by-order",
                               "--radius-edge-ratio",
                               "--max-volume",
                               "--domain",
                               "--compare-one-shot",
                               "--one-shot-output",
                               "--threads",
                               "--force",
                               "--quiet" })
  {
    EXPECT_NE(help.Out.find(option), std::string::npos) << option;
  }
  // The spellings before 0.2 are accepted for one release, but no longer offered.
  EXPECT_EQ(help.Out.find("--source-landmarks"), std::string::npos) << help.Out;
  EXPECT_EQ(help.Out.find("--target-landmarks"), std::string::npos) << help.Out;
  EXPECT_TRUE(NoEntries(m_Directory, { "cube.off", "pairs.csv" }));
}

} // namespace
