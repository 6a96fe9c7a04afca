// `foldfree isosurface` in-process on synthetic label maps of known topology, the report, colouring, pictures and bad
// input.
#include "ffCommand.h"
#include "ffIsosurfaceCommand.h"
#include "ffWarpCommand.h"

#include "ffCommandRun.h"
#include "ffReportSchemaTesting.h"
#include "ffSurfaceIO.h"
#include "ffSurfaceRendering.h"
#include "ffTestImages.h"
#include "ffTestingHelpers.h"

#include "itkImageFileWriter.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

namespace
{
namespace fs = std::filesystem;
using foldfree::testing::CommandRun;
using ImageType = itk::Image<float, 3>;

CommandRun
RunIsosurface(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunIsosurfaceCommand, args);
}

nlohmann::json
ReadJSON(const fs::path & path)
{
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

// A 48^3 volume, spacing 1.25 mm, Colin27's orientation (direction diag(-1, -1, 1)), values from f(LPS point).
std::string
WriteVolume(const fs::path & path, const std::function<float(const ImageType::PointType &)> & f)
{
  auto image = foldfree::testing::FlippedAxesImage<ImageType>(48, { 1.25, 1.25, 1.25 }, { 30.0, 30.0, -30.0 });
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    ImageType::PointType point;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), point);
    it.Set(f(point));
  }
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(path.string());
  writer->Update();
  return path.string();
}

/** Width and height of a PNG: the big-endian words at bytes 16 and 20 of its header. */
std::pair<int, int>
PNGSize(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  std::vector<unsigned char> header(24, 0);
  file.read(reinterpret_cast<char *>(header.data()), 24);
  const auto word = [&](int at)
  { return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3]; };
  return { word(16), word(20) };
}

double
Norm(const ImageType::PointType & p, double x, double y, double z)
{
  return std::sqrt((p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y) + (p[2] - z) * (p[2] - z));
}

class IsosurfaceCommand : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Directory = foldfree::testing::TestOutputDirectory(
      std::string("IsosurfaceCommand_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    // Label 2: a ball of radius 8 at (-6, 0, 0) and one of radius 6 at (12, 0, 0) (two components, each a sphere);
    // label 3: a solid torus around the z axis at z = 10 (one component, genus 1); background 0.
    m_Labels = WriteVolume(m_Directory / "labels.nii.gz",
                           [](const ImageType::PointType & p)
                           {
                             if (Norm(p, -6, 0, 0) < 8.0 || Norm(p, 12, 0, 0) < 6.0)
                             {
                               return 2.0f;
                             }
                             const double ring = std::sqrt(p[0] * p[0] + p[1] * p[1]) - 14.0;
                             return ring * ring + (p[2] - 14.0) * (p[2] - 14.0) < 4.0 * 4.0 ? 3.0f : 0.0f;
                           });
  }
  std::string
  Path(const std::string & name) const
  {
    return (m_Directory / name).string();
  }
  fs::path m_Directory;
  std::string m_Labels;
};

TEST_F(IsosurfaceCommand, LabelTopologyIsReported)
{
  CommandRun run = RunIsosurface(
    { "--image", m_Labels, "--label", "2", "--output", Path("balls.vtp"), "--report", Path("balls.json") });
  ASSERT_EQ(run.Code, 0) << run.Err;
  nlohmann::json report = ReadJSON(Path("balls.json"));
  FOLDFREE_EXPECT_REPORT_VALID(Path("balls.json"));
  EXPECT_EQ(report["command"], "isosurface");
  EXPECT_EQ(report["inputs"]["image"], m_Labels);
  EXPECT_EQ(report["outputs"]["surface"], Path("balls.vtp"));
  EXPECT_EQ(report["components"].get<int>(), 2);
  EXPECT_EQ(report["euler_characteristic"].get<int>(), 4);
  EXPECT_EQ(report["non_manifold_edges"].get<int>(), 0);
  EXPECT_EQ(report["boundary_edges"].get<int>(), 0);
  EXPECT_EQ(report["self_intersecting_pairs"].get<int>(), 0);
  EXPECT_GT(report["triangles"].get<int>(), 500);
  // The enclosed volume is that of the two balls (marching cubes of a voxelized ball: within 10 %).
  const double balls = 4.0 / 3.0 * M_PI * (8.0 * 8.0 * 8.0 + 6.0 * 6.0 * 6.0);
  EXPECT_NEAR(report["enclosed_volume"].get<double>(), balls, 0.1 * balls);
  // In LPS: the written surface lies where the balls are (x from -14 to 18).
  const foldfree::TriangleSurface surface = foldfree::ReadSurface(Path("balls.vtp"));
  EXPECT_NEAR(surface.Vertices.col(0).minCoeff(), -14.0, 1.5);
  EXPECT_NEAR(surface.Vertices.col(0).maxCoeff(), 18.0, 1.5);

  run = RunIsosurface(
    { "--image", m_Labels, "--label", "3", "--output", Path("torus.stl"), "--report", Path("torus.json") });
  ASSERT_EQ(run.Code, 0) << run.Err;
  report = ReadJSON(Path("torus.json"));
  EXPECT_EQ(report["components"].get<int>(), 1);
  EXPECT_EQ(report["euler_characteristic"].get<int>(), 0);
  EXPECT_NE(run.Out.find("Euler characteristic 0"), std::string::npos) << run.Out;
}

TEST_F(IsosurfaceCommand, ThresholdAndColouring)
{
  const std::string intensity =
    WriteVolume(m_Directory / "ball.nii.gz",
                [](const ImageType::PointType & p) { return static_cast<float>(20.0 - Norm(p, 0, 0, 0)); });
  // A linear "det J": 1 + z / 100; on the sphere of radius 10 it ranges over 0.9 .. 1.1.
  const std::string linear =
    WriteVolume(m_Directory / "linear.nii.gz",
                [](const ImageType::PointType & p) { return static_cast<float>(1.0 + p[2] / 100.0); });
  const CommandRun run = RunIsosurface({ "--image",
                                         intensity,
                                         "--threshold",
                                         "10",
                                         "--output",
                                         Path("ball.vtp"),
                                         "--color-by",
                                         linear,
                                         "--report",
                                         Path("ball.json") });
  ASSERT_EQ(run.Code, 0) << run.Err;
  const nlohmann::json report = ReadJSON(Path("ball.json"));
  FOLDFREE_EXPECT_REPORT_VALID(Path("ball.json"));
  EXPECT_EQ(report["inputs"]["color_by"], linear);
  EXPECT_EQ(report["color_by"]["image"], linear);
  EXPECT_EQ(report["components"].get<int>(), 1);
  EXPECT_EQ(report["euler_characteristic"].get<int>(), 2);
  EXPECT_NEAR(report["enclosed_volume"].get<double>(), 4.0 / 3.0 * M_PI * 1000.0, 0.02 * 4.0 / 3.0 * M_PI * 1000.0);
  EXPECT_NEAR(report["color_by"]["min"].get<double>(), 0.9, 0.005);
  EXPECT_NEAR(report["color_by"]["max"].get<double>(), 1.1, 0.005);
  const foldfree::TriangleSurface surface = foldfree::ReadSurface(Path("ball.vtp"));
  ASSERT_EQ(surface.PointData.size(), 1u);
  // Trilinear sampling of a linear function is exact: each vertex carries 1 + z / 100.
  const Eigen::VectorXd expected = (1.0 + surface.Vertices.col(2).array() / 100.0).matrix();
  EXPECT_LT((surface.PointData[0].Values.col(0) - expected).cwiseAbs().maxCoeff(), 1e-5);
}

TEST_F(IsosurfaceCommand, PictureUnderADisplay)
{
  std::string reason;
  if (!foldfree::CanRenderOffscreen(reason))
  {
    GTEST_SKIP() << "no offscreen rendering here (" << reason << "); CTest runs this under xvfb-run";
  }
  const CommandRun run = RunIsosurface({ "--image",
                                         m_Labels,
                                         "--label",
                                         "3",
                                         "--output",
                                         Path("torus.vtp"),
                                         "--png",
                                         Path("torus.png"),
                                         "--size",
                                         "320x240",
                                         "--camera",
                                         "superior" });
  ASSERT_EQ(run.Code, 0) << run.Err;
  ASSERT_TRUE(fs::exists(Path("torus.png")));
  EXPECT_EQ(PNGSize(Path("torus.png")), std::make_pair(320, 240));
}

TEST_F(IsosurfaceCommand, BadInput)
{
  // Both selections, or neither: usage errors.
  EXPECT_EQ(RunIsosurface({ "--image", m_Labels, "--label", "2", "--threshold", "1", "--output", Path("a.vtp") }).Code,
            foldfree::ExitUsage);
  EXPECT_EQ(RunIsosurface({ "--image", m_Labels, "--output", Path("a.vtp") }).Code, foldfree::ExitUsage);
  // A label that is not in the image: the message names the image and the label; nothing written.
  CommandRun run =
    RunIsosurface({ "--image", m_Labels, "--label", "7", "--output", Path("a.vtp"), "--report", Path("a.json") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("labels.nii.gz"), std::string::npos) << run.Err;
  EXPECT_NE(run.Err.find("label 7"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(Path("a.vtp")));
  EXPECT_FALSE(fs::exists(Path("a.json")));
  // Missing image, unknown surface extension, a picture that is not a PNG.
  run = RunIsosurface({ "--image", Path("absent.nii.gz"), "--label", "2", "--output", Path("a.vtp") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("absent.nii.gz"), std::string::npos) << run.Err;
  run = RunIsosurface({ "--image", m_Labels, "--label", "2", "--output", Path("a.nii.gz") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find(".vtp"), std::string::npos) << run.Err;
  run = RunIsosurface({ "--image", m_Labels, "--label", "2", "--output", Path("a.vtp"), "--png", Path("a.jpg") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("--png"), std::string::npos) << run.Err;
  run = RunIsosurface(
    { "--image", m_Labels, "--label", "2", "--output", Path("a.vtp"), "--png", Path("a.png"), "--size", "20x" });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("--size"), std::string::npos) << run.Err;
  // An existing output is kept without --force.
  std::ofstream(Path("kept.vtp")) << "mine";
  run = RunIsosurface({ "--image", m_Labels, "--label", "2", "--output", Path("kept.vtp") });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_EQ(foldfree::testing::ReadText(Path("kept.vtp")), "mine");
  EXPECT_FALSE(fs::exists(Path("a.vtp")));
}

TEST_F(IsosurfaceCommand, NoDisplayIsAClearError)
{
  const char * display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  unsetenv("DISPLAY");
  const CommandRun run =
    RunIsosurface({ "--image", m_Labels, "--label", "2", "--output", Path("a.vtp"), "--png", Path("a.png") });
  if (!saved.empty())
  {
    setenv("DISPLAY", saved.c_str(), 1);
  }
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("xvfb-run"), std::string::npos) << run.Err;
  EXPECT_FALSE(fs::exists(Path("a.vtp")));
}

TEST_F(IsosurfaceCommand, WarpSnapshots)
{
  std::string reason;
  if (!foldfree::CanRenderOffscreen(reason))
  {
    GTEST_SKIP() << "no offscreen rendering here (" << reason << "); CTest runs this under xvfb-run";
  }
  const std::string intensity = WriteVolume(m_Directory / "ball.nii.gz",
                                            [](const ImageType::PointType & p)
                                            { return static_cast<float>(std::max(0.0, 20.0 - Norm(p, 0, 0, 0))); });
  std::ofstream(Path("pairs.csv")) << "fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z\n"
                                      "-20,-20,-20,-20,-20,-20\n20,-20,-20,20,-20,-20\n-20,20,-20,-20,20,-20\n"
                                      "-20,-20,20,-20,-20,20\n2,0,0,-1,0,0\n";
  fs::create_directories(Path("pictures"));
  const std::vector<std::string> args{ "--moving",        intensity,         "--landmarks",
                                       Path("pairs.csv"), "--output",        Path("warped.nii.gz"),
                                       "--report",        Path("warp.json"), "--snapshots",
                                       Path("pictures"),  "--quiet" };
  const CommandRun run = foldfree::testing::RunCommand(foldfree::RunWarpCommand, args);
  ASSERT_EQ(run.Code, 0) << run.Err;
  const nlohmann::json report = ReadJSON(Path("warp.json"));
  ASSERT_EQ(report["outputs"]["snapshots"].size(), 5u);
  for (const char * name :
       { "slice-axial.png", "slice-coronal.png", "slice-sagittal.png", "surface-left.png", "surface-superior.png" })
  {
    EXPECT_GT(fs::file_size(m_Directory / "pictures" / name), 1000u) << name;
  }
  // Again without --force: the pictures are outputs like any other; and a folder that does not exist.
  const auto warpWithSnapshots = [&](const std::string & folder)
  {
    return foldfree::testing::RunCommand(foldfree::RunWarpCommand,
                                         { "--moving",
                                           intensity,
                                           "--landmarks",
                                           Path("pairs.csv"),
                                           "--output",
                                           Path("warped2.nii.gz"),
                                           "--snapshots",
                                           folder });
  };
  CommandRun again = warpWithSnapshots(Path("pictures"));
  EXPECT_EQ(again.Code, foldfree::ExitFailure);
  EXPECT_NE(again.Err.find("--force"), std::string::npos) << again.Err;
  again = warpWithSnapshots(Path("absent"));
  EXPECT_EQ(again.Code, foldfree::ExitFailure);
  EXPECT_NE(again.Err.find("absent"), std::string::npos) << again.Err;
  EXPECT_FALSE(fs::exists(Path("warped2.nii.gz")));
}

TEST_F(IsosurfaceCommand, SlicesWithOverlayAndLandmarks)
{
  const std::string detJ = WriteVolume(m_Directory / "detj.nii.gz",
                                       [](const ImageType::PointType & p)
                                       { return static_cast<float>(p[0] > 20.0 ? -0.5 : 1.0 + p[2] / 100.0); });
  std::ofstream(Path("points.csv")) << "x,y,z\n-6,0,0\n12,0,0\n";
  fs::create_directories(Path("slices"));
  const CommandRun run = RunIsosurface({ "--image",
                                         m_Labels,
                                         "--label",
                                         "2",
                                         "--output",
                                         Path("balls.vtp"),
                                         "--color-by",
                                         detJ,
                                         "--slices",
                                         Path("slices"),
                                         "--landmarks",
                                         Path("points.csv"),
                                         "--report",
                                         Path("r.json") });
  ASSERT_EQ(run.Code, 0) << run.Err;
  EXPECT_EQ(ReadJSON(Path("r.json"))["outputs"]["slices"].size(), 3u);
  for (const char * name : { "slice-axial.png", "slice-coronal.png", "slice-sagittal.png" })
  {
    ASSERT_TRUE(fs::exists(m_Directory / "slices" / name)) << name;
    // 48 voxels of 1.25 mm at 2 pixels per mm: 120 x 120 pixels.
    EXPECT_EQ(PNGSize((m_Directory / "slices" / name).string()), std::make_pair(120, 120)) << name;
  }
  // Again: the slices exist now, so without --force nothing is written.
  CommandRun again =
    RunIsosurface({ "--image", m_Labels, "--label", "2", "--output", Path("balls2.vtp"), "--slices", Path("slices") });
  EXPECT_EQ(again.Code, foldfree::ExitFailure);
  EXPECT_NE(again.Err.find("--force"), std::string::npos) << again.Err;
  EXPECT_FALSE(fs::exists(Path("balls2.vtp")));
  // Landmarks without slices, a folder that does not exist, an overlay on another grid.
  again = RunIsosurface(
    { "--image", m_Labels, "--label", "2", "--output", Path("balls2.vtp"), "--landmarks", Path("points.csv") });
  EXPECT_EQ(again.Code, foldfree::ExitFailure);
  EXPECT_NE(again.Err.find("--slices"), std::string::npos) << again.Err;
  again =
    RunIsosurface({ "--image", m_Labels, "--label", "2", "--output", Path("balls2.vtp"), "--slices", Path("absent") });
  EXPECT_EQ(again.Code, foldfree::ExitFailure);
  EXPECT_NE(again.Err.find("absent"), std::string::npos) << again.Err;
  auto small = ImageType::New();
  ImageType::SizeType size;
  size.Fill(8);
  small->SetRegions(size);
  small->Allocate(true);
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(small);
  writer->SetFileName(Path("small.nii.gz"));
  writer->Update();
  fs::create_directories(Path("slices2"));
  again = RunIsosurface({ "--image",
                          m_Labels,
                          "--label",
                          "2",
                          "--output",
                          Path("balls2.vtp"),
                          "--color-by",
                          Path("small.nii.gz"),
                          "--slices",
                          Path("slices2") });
  EXPECT_EQ(again.Code, foldfree::ExitFailure);
  EXPECT_NE(again.Err.find("grid"), std::string::npos) << again.Err;
  EXPECT_FALSE(fs::exists(Path("balls2.vtp")));
  EXPECT_TRUE(fs::is_empty(Path("slices2")));
}

TEST_F(IsosurfaceCommand, HelpListsEveryOption)
{
  const CommandRun help = RunIsosurface({ "--help" });
  EXPECT_EQ(help.Code, 0);
  for (const char * option : { "--image",
                               "--label",
                               "--threshold",
                               "--output",
                               "--smooth",
                               "--png",
                               "--color-by",
                               "--camera",
                               "--size",
                               "--range",
                               "--report",
                               "--force" })
  {
    EXPECT_NE(help.Out.find(option), std::string::npos) << option;
  }
}

} // namespace
