// --qc-report of every command that has one, checked the way a user sees the page: each page is opened in headless
// Chromium by Testing/QCReport/check-qc-report.py (no network request, every picture decodes and is not blank, the
// DOM's summary equals the JSON report field by field, the first line is the verdict, a 1280x1024 screenshot is not
// blank). Runs that did not converge or that fold must say so in that first line.
#include "ffDeform2DCommand.h"
#include "ffIsosurfaceCommand.h"
#include "ffJacobianCommand.h"
#include "ffTetWarpCommand.h"
#include "ffTexMapCommand.h"
#include "ffWarpCommand.h"

#include "ffCommandRun.h"
#include "ffDiskEmbedding.h"
#include "ffSurfaceIO.h"
#include "ffTestingHelpers.h"

#include "itkImage.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkVector.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace
{

namespace fs = std::filesystem;
using foldfree::testing::CommandRun;
using foldfree::testing::RunCommand;

struct CheckerRun
{
  int Code{ -1 };
  std::string Output;
};

/** Runs the independent checker on a page and its JSON report. */
CheckerRun
CheckPage(const fs::path & page, const fs::path & report, const std::string & expect, int minimumImages)
{
  CheckerRun run;
  const std::string command = std::string("'") + FOLDFREE_PYTHON + "' '" + FOLDFREE_QC_CHECKER + "' '" +
                              FOLDFREE_CHROMIUM + "' '" + page.string() + "' '" + report.string() + "' --expect " +
                              expect + " --min-images " + std::to_string(minimumImages) + " --screenshot '" +
                              (page.parent_path() / (page.stem().string() + "-screenshot.png")).string() + "' 2>&1";
  std::unique_ptr<FILE, int (*)(FILE *)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe)
  {
    return run;
  }
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), int(buffer.size()), pipe.get()) != nullptr)
  {
    run.Output += buffer.data();
  }
  const int status = pclose(pipe.release());
  run.Code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

nlohmann::json
ReadJSON(const fs::path & path)
{
  std::ifstream stream(path);
  return nlohmann::json::parse(stream);
}

class QCReport : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    ASSERT_TRUE(std::string(FOLDFREE_CHROMIUM).find("NOTFOUND") == std::string::npos)
      << "chromium was not found when the build was configured: install it (Applications/Scripts/"
         "install-dependencies.sh installs Debian's chromium) and configure again";
    m_Folder = foldfree::testing::TestOutputDirectory(std::string("QCReport.") +
                                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }

  /** Checks the page with the checker and prints what it found. */
  void
  ExpectPage(const std::string & name, const std::string & expect, int minimumImages)
  {
    const CheckerRun check = CheckPage(m_Folder / (name + ".html"), m_Folder / (name + ".json"), expect, minimumImages);
    std::cout << check.Output;
    EXPECT_EQ(check.Code, 0) << check.Output;
  }

  std::string
  Path(const std::string & name) const
  {
    return (m_Folder / name).string();
  }

  /** Colin27 onto the bundled landmarks, written into the test's folder, with `extra` options. */
  std::vector<std::string>
  Colin27Warp(const std::vector<std::string> & extra) const
  {
    std::vector<std::string> args{ "--moving",
                                   foldfree::testing::PackageFile("mricron-data", "ch2.nii.gz"),
                                   "--fixed-landmarks",
                                   foldfree::testing::DataPath("Landmarks/colin27-fixed.fcsv"),
                                   "--moving-landmarks",
                                   foldfree::testing::DataPath("Landmarks/colin27-moving.fcsv"),
                                   "--output",
                                   Path("warped.nii"),
                                   "--quiet" };
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }

  fs::path m_Folder;
};

std::string
Colin27()
{
  return foldfree::testing::PackageFile("mricron-data", "ch2.nii.gz");
}

TEST_F(QCReport, WarpThatStopsShortSaysNotConvergedFirst)
{
  if (Colin27().empty())
  {
    GTEST_SKIP() << "mricron-data is not installed";
  }
  const CommandRun run = RunCommand(foldfree::RunWarpCommand,
                                    Colin27Warp({ "--kernel",
                                                  "gaussian:30",
                                                  "--max-iterations",
                                                  "1",
                                                  "--report",
                                                  Path("warp.json"),
                                                  "--qc-report",
                                                  Path("warp.html") }));
  ASSERT_EQ(run.Code, 1) << run.Err << run.Out;
  EXPECT_FALSE(ReadJSON(m_Folder / "warp.json")["solve"]["converged"].get<bool>());
  // Slices through 10 landmarks (3 orientations, before, after and the det J overlay) and through the smallest det J.
  ExpectPage("warp", "bad", 10 * 9 + 9);
}

TEST_F(QCReport, WarpRefusesAPageThatIsNotHTMLBeforeAnyWork)
{
  if (Colin27().empty())
  {
    GTEST_SKIP() << "mricron-data is not installed";
  }
  const CommandRun run = RunCommand(foldfree::RunWarpCommand, Colin27Warp({ "--qc-report", Path("page.txt") }));
  EXPECT_NE(run.Code, 0);
  EXPECT_NE(run.Err.find("--qc-report '" + Path("page.txt") + "': the page is written as HTML"), std::string::npos)
    << run.Err;
  EXPECT_TRUE(foldfree::testing::FilesIn(m_Folder).empty());
}

/** A 32^3 field whose x-displacement bulges so steeply that det J = 1 + du/dx < 0 near its centre. */
void
WriteFoldingField(const fs::path & path)
{
  using FieldType = itk::Image<itk::Vector<float, 3>, 3>;
  auto field = FieldType::New();
  FieldType::RegionType region;
  region.SetSize({ { 32, 32, 32 } });
  field->SetRegions(region);
  field->Allocate();
  itk::ImageRegionIteratorWithIndex<FieldType> it(field, region);
  for (; !it.IsAtEnd(); ++it)
  {
    const auto index = it.GetIndex();
    const double r2 = std::pow(index[0] - 16.0, 2) + std::pow(index[1] - 16.0, 2) + std::pow(index[2] - 16.0, 2);
    itk::Vector<float, 3> u;
    u.Fill(0.0f);
    // d/dx (8 exp(-r^2 / 18)) reaches 8 / 3 exp(-1/2) = 1.6 > 1 at x = 13, 19: det J < 0 there.
    u[0] = static_cast<float>(8.0 * std::exp(-r2 / 18.0));
    it.Set(u);
  }
  auto writer = itk::ImageFileWriter<FieldType>::New();
  writer->SetInput(field);
  writer->SetFileName(path.string());
  writer->Update();
}

TEST_F(QCReport, JacobianOfAFoldingFieldSaysFoldsFirst)
{
  WriteFoldingField(m_Folder / "folding-field.nii.gz");
  const CommandRun run = RunCommand(foldfree::RunJacobianCommand,
                                    { "--field",
                                      Path("folding-field.nii.gz"),
                                      "--report",
                                      Path("jacobian.json"),
                                      "--qc-report",
                                      Path("jacobian.html"),
                                      "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  EXPECT_GT(ReadJSON(m_Folder / "jacobian.json")["folded_voxels_central_difference"].get<long>(), 0);
  ExpectPage("jacobian", "bad", 3);
}

/** Pairs on `vertices` of a long mesh: the extremes of each end along every axis, the upper end moved sideways by
 * `shift` of the length. */
void
WriteBendLandmarks(const fs::path & path, const foldfree::PointMatrix<3> & vertices, double shift)
{
  const Eigen::RowVector3d lower = vertices.colwise().minCoeff();
  const Eigen::RowVector3d upper = vertices.colwise().maxCoeff();
  Eigen::Index axis = 0;
  (upper - lower).maxCoeff(&axis);
  const double length = upper(axis) - lower(axis);
  std::ofstream file(path);
  file << "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z,label\n" << std::setprecision(17);
  int written = 0;
  for (const bool top : { false, true })
  {
    for (Eigen::Index d = 0; d < 3; ++d)
    {
      for (const double sign : { -1.0, 1.0 })
      {
        Eigen::Index best = -1;
        for (Eigen::Index v = 0; v < vertices.rows(); ++v)
        {
          const bool inEnd =
            top ? vertices(v, axis) > upper(axis) - 0.15 * length : vertices(v, axis) < lower(axis) + 0.15 * length;
          if (inEnd && (best < 0 || sign * vertices(v, d) > sign * vertices(best, d)))
          {
            best = v;
          }
        }
        if (d == axis && sign > 0 && !top)
        {
          continue;
        }
        Eigen::RowVector3d moving = vertices.row(best);
        if (top)
        {
          moving((axis + 1) % 3) += shift * length;
        }
        file << vertices(best, 0) << "," << vertices(best, 1) << "," << vertices(best, 2) << "," << moving(0) << ","
             << moving(1) << "," << moving(2) << ",L" << ++written << "\n";
      }
    }
  }
}

TEST_F(QCReport, TetWarpOfTheFemurAndOneThatStopsShort)
{
  const std::string femur = foldfree::testing::ExtractCGALMesh("femur.off", "QCReport.femur");
  if (femur.empty())
  {
    GTEST_SKIP() << "femur.off not found: install the Debian package libcgal-demo";
  }
  WriteBendLandmarks(m_Folder / "bend.csv", foldfree::ReadSurface(femur).Vertices, 0.1);
  const CommandRun run = RunCommand(foldfree::RunTetWarpCommand,
                                    { "--mesh",
                                      femur,
                                      "--landmarks",
                                      Path("bend.csv"),
                                      "--output",
                                      Path("femur.vtu"),
                                      "--report",
                                      Path("tetwarp.json"),
                                      "--qc-report",
                                      Path("tetwarp.html"),
                                      "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  ExpectPage("tetwarp", "good", 2);

  // Bent by 60 % of its length in one iteration: the per-tetrahedron check stops it short.
  WriteBendLandmarks(m_Folder / "big-bend.csv", foldfree::ReadSurface(femur).Vertices, 0.6);
  const CommandRun short_ = RunCommand(foldfree::RunTetWarpCommand,
                                       { "--mesh",
                                         femur,
                                         "--landmarks",
                                         Path("big-bend.csv"),
                                         "--max-iterations",
                                         "1",
                                         "--output",
                                         Path("short.vtu"),
                                         "--report",
                                         Path("short.json"),
                                         "--qc-report",
                                         Path("short.html"),
                                         "--quiet" });
  ASSERT_EQ(short_.Code, 1) << short_.Err << short_.Out;
  ExpectPage("short", "bad", 2);
}

TEST_F(QCReport, TexMapOfCGALsHead)
{
  const std::string head = foldfree::testing::ExtractCGALMesh("head.off", "QCReport.head");
  if (head.empty())
  {
    GTEST_SKIP() << "head.off not found: install the Debian package libcgal-demo";
  }
  const foldfree::TriangleSurface surface = foldfree::ReadSurface(head);
  const foldfree::DiskEmbedding embedding =
    foldfree::EmbedDisk(surface.Vertices, surface.Triangles, foldfree::ConvexBoundary::Circle, "head.off");
  // Twelve interior vertices at least 0.08 apart in the embedding, each pushed up to 0.05.
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, int(surface.Vertices.rows()) - 1);
  std::vector<int> chosen;
  std::ofstream file(m_Folder / "constraints.csv");
  file << "vertex,u,v\n" << std::setprecision(17);
  while (chosen.size() < 12)
  {
    const int v = pick(random);
    const Eigen::RowVector2d p = embedding.UV.row(v);
    bool far = (p - Eigen::RowVector2d(0.5, 0.5)).norm() <= 0.4;
    for (const int c : chosen)
    {
      far = far && (embedding.UV.row(c) - p).norm() > 0.08;
    }
    if (far)
    {
      chosen.push_back(v);
      file << v << "," << p.x() + 0.05 * unit(random) << "," << p.y() + 0.05 * unit(random) << "\n";
    }
  }
  file.close();
  const CommandRun run = RunCommand(foldfree::RunTexMapCommand,
                                    { "--mesh",
                                      head,
                                      "--constraints",
                                      Path("constraints.csv"),
                                      "--output",
                                      Path("head.obj"),
                                      "--report",
                                      Path("texmap.json"),
                                      "--qc-report",
                                      Path("texmap.html"),
                                      "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  ExpectPage("texmap", "good", 3);
}

TEST_F(QCReport, Deform2DOfTheBrainSlice)
{
  const std::string brain = foldfree::testing::PackageFile("insighttoolkit5-examples", "BrainProtonDensitySlice.png");
  if (brain.empty())
  {
    GTEST_SKIP() << "insighttoolkit5-examples is not installed";
  }
  std::ofstream(m_Folder / "constraints.csv")
    << "x,y,target_x,target_y\n0,0,0,0\n180,0,180,0\n0,216,0,216\n180,216,180,216\n90,108,140,60\n60,160,100,200\n";
  const CommandRun run = RunCommand(foldfree::RunDeform2DCommand,
                                    { "--image",
                                      brain,
                                      "--constraints",
                                      Path("constraints.csv"),
                                      "--output",
                                      Path("deformed.png"),
                                      "--report",
                                      Path("deform2d.json"),
                                      "--qc-report",
                                      Path("deform2d.html"),
                                      "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  ExpectPage("deform2d", "good", 2);
}

TEST_F(QCReport, IsosurfaceOfAnAALRegion)
{
  const std::string aal = foldfree::testing::PackageFile("mricron-data", "aal.nii.gz");
  if (aal.empty())
  {
    GTEST_SKIP() << "mricron-data is not installed";
  }
  const CommandRun run = RunCommand(foldfree::RunIsosurfaceCommand,
                                    { "--image",
                                      aal,
                                      "--label",
                                      "1",
                                      "--output",
                                      Path("region.vtp"),
                                      "--report",
                                      Path("isosurface.json"),
                                      "--qc-report",
                                      Path("isosurface.html") });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  ExpectPage("isosurface", "good", 2);
}

} // namespace
