// `foldfree magnify` in-process on the real brain slice of insighttoolkit5-examples: the ROI is enlarged by the zoom
// (measured on the deformed mesh), nothing flips, the view field outside stays nearly undistorted, Poisson cloning
// leaves no seam, frames of a video get the same magnification, and bad input leaves nothing behind.
#include "ffCommand.h"
#include "ffMagnifyCommand.h"

#include "ffCommandRun.h"
#include "ffPictureTesting.h"
#include "ffReportSchemaTesting.h"
#include "ffTestingHelpers.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace
{
namespace fs = std::filesystem;
using foldfree::testing::CommandRun;
using GreyImage = itk::Image<unsigned char, 2>;

CommandRun
RunMagnify(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunMagnifyCommand, args);
}

GreyImage::Pointer
ReadGrey(const fs::path & path)
{
  return foldfree::testing::ReadPicture<GreyImage>(path);
}

nlohmann::json
ReadJSON(const fs::path & path)
{
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

class MagnifyCommand : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Folder = foldfree::testing::TestOutputDirectory(std::string("MagnifyCommand.") +
                                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    m_Brain = foldfree::testing::PackageFile("insighttoolkit5-examples", "BrainProtonDensitySlice.png");
    if (m_Brain.empty())
    {
      GTEST_SKIP() << "Debian package insighttoolkit5-examples is not installed";
    }
  }

  fs::path m_Folder;
  std::string m_Brain;
};

TEST_F(MagnifyCommand, BrainSliceROIIsEnlargedWithoutAFoldOrASeam)
{
  const CommandRun run = RunMagnify({ "--image",
                                      m_Brain,
                                      "--roi",
                                      "70,90,40,40",
                                      "--zoom",
                                      "1.6",
                                      "--output",
                                      (m_Folder / "magnified.png").string(),
                                      "--png",
                                      (m_Folder / "mesh.png").string(),
                                      "--report",
                                      (m_Folder / "report.json").string() });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  const nlohmann::json report = ReadJSON(m_Folder / "report.json");
  std::cout << report["measured_zoom"] << " outside " << report["distortion_outside_roi"] << " seams "
            << report["frames"][0] << "\n";
  // The ROI boundary is enlarged by the zoom, measured on the deformed mesh.
  EXPECT_NEAR(report["measured_zoom"][0].get<double>(), 1.6, 1e-3);
  EXPECT_NEAR(report["measured_zoom"][1].get<double>(), 1.6, 1e-3);
  FOLDFREE_EXPECT_REPORT_VALID((m_Folder / "report.json").string());
  EXPECT_EQ(report["quality"]["folded"], 0);
  EXPECT_GT(report["quality"]["min_det_j"].get<double>(), 0.0);
  EXPECT_TRUE(report["solve"]["converged"].get<bool>());
  EXPECT_EQ(report["solve"]["unit"], "pixel");
  EXPECT_LE(report["constraints"]["max_residual"].get<double>(), report["solve"]["tolerance"].get<double>());
  EXPECT_EQ(report["constraints"]["count"].get<int>(),
            report["roi_constraints"].get<int>() + report["border_constraints"].get<int>());
  EXPECT_FALSE(report.contains("baselines"));
  EXPECT_EQ(report["inputs"]["image"], m_Brain);
  // Outside the enlarged ROI the view field is compressed only mildly: a mean singular-value ratio below 1.5.
  EXPECT_LT(report["distortion_outside_roi"]["mean_condition_number"].get<double>(), 1.5);
  // The seam: pasting adds a jump across the ROI border over what the view field has there by itself; Poisson
  // cloning removes at least three quarters of it.
  const auto & frame = report["frames"][0];
  const double field = frame["seam_jump_view_field"].get<double>();
  const double pasted = frame["seam_jump_pasted"].get<double>();
  const double blended = frame["seam_jump"].get<double>();
  EXPECT_GT(pasted - field, 1.0);
  EXPECT_LT(blended - field, 0.25 * (pasted - field));

  // The output: the input's grid and type; the enlarged ROI's centre shows the ROI's centre, a corner of the image
  // (held) keeps its value.
  const GreyImage::Pointer input = ReadGrey(m_Brain);
  const GreyImage::Pointer output = ReadGrey(m_Folder / "magnified.png");
  ASSERT_EQ(output->GetLargestPossibleRegion().GetSize(), input->GetLargestPossibleRegion().GetSize());
  GreyImage::IndexType centre{ { 90, 110 } }, corner{ { 0, 0 } };
  // Poisson cloning shifts the patch by the membrane of its border differences, a few grey levels at the centre.
  EXPECT_NEAR(double(output->GetPixel(centre)), double(input->GetPixel(centre)), 8.0);
  EXPECT_EQ(output->GetPixel(corner), input->GetPixel(corner));
  // An ROI feature at distance d from the centre appears at 1.6 d: compare a row through the centre.
  double error = 0.0;
  int samples = 0;
  for (int dx = -15; dx <= 15; dx += 5)
  {
    GreyImage::IndexType at{ { 90 + itk::IndexValueType(std::lround(1.6 * dx)), 110 } };
    GreyImage::IndexType from{ { 90 + dx, 110 } };
    error += std::abs(double(output->GetPixel(at)) - double(input->GetPixel(from)));
    ++samples;
  }
  EXPECT_LT(error / samples, 12.0) << "the enlarged patch shows the ROI scaled about its centre";
  EXPECT_TRUE(fs::exists(m_Folder / "mesh.png"));
}

TEST_F(MagnifyCommand, FramesOfAVideoGetTheSameMagnification)
{
  const fs::path frames = m_Folder / "frames";
  const fs::path outputs = m_Folder / "out";
  fs::create_directories(frames);
  fs::create_directories(outputs);
  const GreyImage::Pointer input = ReadGrey(m_Brain);
  // Three frames: the slice, and the slice brighter by 10 and 20 grey levels.
  for (int f = 0; f < 3; ++f)
  {
    auto frame = GreyImage::New();
    frame->SetRegions(input->GetLargestPossibleRegion());
    frame->Allocate();
    const std::size_t count = input->GetLargestPossibleRegion().GetNumberOfPixels();
    for (std::size_t p = 0; p < count; ++p)
    {
      frame->GetBufferPointer()[p] = (unsigned char)std::min(255, int(input->GetBufferPointer()[p]) + 10 * f);
    }
    auto writer = itk::ImageFileWriter<GreyImage>::New();
    writer->SetInput(frame);
    writer->SetFileName((frames / ("frame" + std::to_string(f) + ".png")).string());
    writer->Update();
  }
  const CommandRun run = RunMagnify({ "--frames",
                                      (frames / "frame*.png").string(),
                                      "--roi",
                                      "70,90,40,40",
                                      "--zoom",
                                      "1.5",
                                      "--output",
                                      outputs.string(),
                                      "--report",
                                      (m_Folder / "report.json").string(),
                                      "--quiet" });
  ASSERT_EQ(run.Code, 0) << run.Err << run.Out;
  const nlohmann::json report = ReadJSON(m_Folder / "report.json");
  FOLDFREE_EXPECT_REPORT_VALID((m_Folder / "report.json").string());
  EXPECT_EQ(report["frames"].size(), 3u);
  EXPECT_EQ(report["inputs"]["frames"].size(), 3u);
  EXPECT_EQ(report["outputs"]["frames"].size(), 3u);
  const GreyImage::Pointer first = ReadGrey(outputs / "frame0.png");
  const GreyImage::Pointer second = ReadGrey(outputs / "frame1.png");
  // The same deformation for every frame: frame 1 is frame 0 brighter by 10 wherever neither clipped.
  int compared = 0, off = 0;
  const std::size_t count = first->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t p = 0; p < count; ++p)
  {
    const int a = first->GetBufferPointer()[p], b = second->GetBufferPointer()[p];
    if (a > 5 && a < 240)
    {
      ++compared;
      off += std::abs(b - a - 10) > 1;
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_LT(off, compared / 100);
}

TEST_F(MagnifyCommand, BadInputExitsNonZeroWithAMessageAndNoOutput)
{
  const std::string output = (m_Folder / "out.png").string();
  const std::string report = (m_Folder / "report.json").string();
  {
    std::ofstream(m_Folder / "broken.png") << "not a png\n";
  }
  struct Case
  {
    std::string Name;
    std::vector<std::string> Args;
    std::string Expected;
  };
  const std::vector<Case> cases{
    { "ROI outside", { "--image", m_Brain, "--roi", "170,90,40,40", "--zoom", "1.5" }, "--roi" },
    { "zoom not above 1", { "--image", m_Brain, "--roi", "70,90,40,40", "--zoom", "0.8" }, "--zoom" },
    { "enlarged ROI too large", { "--image", m_Brain, "--roi", "60,80,60,60", "--zoom", "3" }, "--zoom" },
    { "unreadable image",
      { "--image", (m_Folder / "broken.png").string(), "--roi", "70,90,40,40", "--zoom", "1.5" },
      "broken.png" },
    { "no frame matches",
      { "--frames", (m_Folder / "none*.png").string(), "--roi", "70,90,40,40", "--zoom", "1.5" },
      "no file matches" },
    { "bad interpolation",
      { "--image", m_Brain, "--roi", "70,90,40,40", "--zoom", "1.5", "--interpolation", "cubic" },
      "--interpolation" },
  };
  for (const Case & c : cases)
  {
    std::vector<std::string> args = c.Args;
    args.insert(args.end(), { "--output", output, "--report", report, "--quiet" });
    const CommandRun run = RunMagnify(args);
    EXPECT_NE(run.Code, 0) << c.Name;
    EXPECT_NE(run.Err.find(c.Expected), std::string::npos) << c.Name << ": " << run.Err;
    EXPECT_FALSE(fs::exists(output)) << c.Name;
    EXPECT_FALSE(fs::exists(report)) << c.Name;
  }
}

TEST(MagnifyCommandHelp, ExplainsEveryOption)
{
  const CommandRun run = RunMagnify({ "--help" });
  EXPECT_EQ(run.Code, 0);
  for (const char * option : { "--image",
                               "--frames",
                               "--roi",
                               "--zoom",
                               "--output",
                               "--report",
                               "--png",
                               "--step",
                               "--interpolation",
                               "--field-interpolation",
                               "--no-blend",
                               "--force",
                               "--quiet" })
  {
    EXPECT_NE(run.Out.find(option), std::string::npos) << option;
  }
}
} // namespace
