#include "ffDemoCommand.h"
#include "ffCommand.h"
#include "ffLandmarkPairTable.h"

#include "ffCommandRun.h"
#include "ffReportSchemaTesting.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{
using foldfree::testing::CommandRun;

CommandRun
RunDemo(const std::vector<std::string> & args)
{
  return foldfree::testing::RunCommand(foldfree::RunDemoCommand, args);
}
} // namespace

TEST(DemoCommand, BundledDataConvergesWithoutFoldingWhereTheOneShotSplineFolds)
{
  const auto directory = foldfree::testing::TestOutputDirectory("DemoCommand.Bundled");
  const std::string report = (directory / "report.json").string();
  const CommandRun run = RunDemo({ "--grid-size", "25", "--report", report });
  ASSERT_EQ(run.Code, foldfree::ExitSuccess) << run.Out << run.Err;
  EXPECT_NE(run.Out.find("converged after"), std::string::npos) << run.Out;

  std::ifstream file(report);
  const nlohmann::json json = nlohmann::json::parse(file);
  FOLDFREE_EXPECT_REPORT_VALID(report);
  EXPECT_EQ(json.at("command"), "demo");
  EXPECT_TRUE(json.at("solve").at("converged").get<bool>());
  EXPECT_EQ(json.at("samples").get<int>(), 25 * 25 * 25);
  EXPECT_EQ(json.at("constraints").at("count").get<int>(), 14);
  EXPECT_LT(json.at("constraints").at("max_residual").get<double>(), json.at("solve").at("tolerance").get<double>());
  EXPECT_EQ(json.at("quality").at("element"), "grid_point");
  EXPECT_EQ(json.at("quality").at("elements").get<int>(), 25 * 25 * 25);
  EXPECT_GT(json.at("quality").at("min_det_j").get<double>(), 0.0);
  EXPECT_EQ(json.at("quality").at("folded").get<int>(), 0);
  EXPECT_GE(json.at("solve").at("rerouted_pairs").get<int>(), 1);
  const nlohmann::json & iterations = json.at("solve").at("iterations");
  EXPECT_EQ(iterations.size(), iterations.back().at("iteration").get<std::size_t>());
  EXPECT_EQ(iterations.size(), json.at("solve").at("iteration_count").get<std::size_t>());
  // The bundled set swaps two landmarks: the one-shot biharmonic spline folds, as DESIGN.md measured for ITK.
  EXPECT_GT(json.at("baselines").at("one_shot").at("folded").get<int>(), 0);
  EXPECT_LT(json.at("baselines").at("one_shot").at("min_det_j").get<double>(), 0.0);
}

TEST(DemoCommand, RunsTwoDimensionalLandmarkFilesWithEveryKernel)
{
  for (const std::vector<std::string> & kernel :
       { std::vector<std::string>{ "--kernel", "tps" },
         std::vector<std::string>{ "--kernel", "biharmonic" },
         std::vector<std::string>{ "--kernel", "gaussian", "--sigma", "30" },
         std::vector<std::string>{ "--kernel", "wendland", "--support", "60" } })
  {
    std::vector<std::string> args = { "--landmarks",
                                      foldfree::testing::DataPath("Landmarks/demo-swap-2d.csv"),
                                      "--quiet" };
    args.insert(args.end(), kernel.begin(), kernel.end());
    const CommandRun run = RunDemo(args);
    EXPECT_EQ(run.Code, foldfree::ExitSuccess) << kernel[1] << "\n" << run.Out << run.Err;
    EXPECT_NE(run.Out.find("41^2 = 1681 grid samples"), std::string::npos) << run.Out;
    EXPECT_NE(run.Out.find(", 0 folded"), std::string::npos) << run.Out;
  }
}

TEST(DemoCommand, HelpExplainsEveryOption)
{
  const CommandRun run = RunDemo({ "--help" });
  EXPECT_EQ(run.Code, foldfree::ExitSuccess);
  for (const char * option : { "--landmarks",
                               "--grid-size",
                               "--margin",
                               "--kernel",
                               "--sigma",
                               "--support",
                               "--safety-factor",
                               "--tolerance",
                               "--max-iterations",
                               "--no-reroute",
                               "--no-one-shot",
                               "--report",
                               "--force",
                               "--quiet" })
  {
    EXPECT_NE(run.Out.find(option), std::string::npos) << option << " missing from\n" << run.Out;
  }
}

TEST(DemoCommand, UsageErrorsExitWithTwo)
{
  CommandRun run = RunDemo({ "--kernel", "cubic" });
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("cubic"), std::string::npos) << run.Err;

  run = RunDemo({ "--kernel", "gaussian" });
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("--sigma"), std::string::npos) << run.Err;

  run = RunDemo({ "--support", "10" });
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("--support applies only to --kernel wendland"), std::string::npos) << run.Err;

  run = RunDemo({ "--safety-factor", "1.5" });
  EXPECT_EQ(run.Code, foldfree::ExitUsage);

  run = RunDemo({ "--landmarks", "no-such-file.csv" });
  EXPECT_EQ(run.Code, foldfree::ExitUsage);
  EXPECT_NE(run.Err.find("no-such-file.csv"), std::string::npos) << run.Err;
}

// CLI11 reads "nan" and "inf" as numbers and its range checks let NaN through: every number option refuses them.
TEST(DemoCommand, NonFiniteNumbersAreUsageErrors)
{
  for (const char * option : { "--tolerance", "--safety-factor", "--margin" })
  {
    for (const char * value : { "nan", "NaN", "inf", "-inf" })
    {
      const CommandRun run = RunDemo({ option, value });
      EXPECT_EQ(run.Code, foldfree::ExitUsage) << option << " " << value << ": " << run.Err;
      EXPECT_NE(run.Err.find(option), std::string::npos) << run.Err;
    }
  }
  const CommandRun run = RunDemo({ "--tolerance", "nan" });
  EXPECT_NE(run.Err.find("finite"), std::string::npos) << run.Err;
}

// A tolerance at least as long as a rerouted leg (the bundled swap's legs are about 14 long) used to make the solve
// plan legs forever without a step, ignoring --max-iterations.
TEST(DemoCommand, ToleranceLongerThanARerouteLegEnds)
{
  for (const char * tolerance : { "15", "20", "100", "1e9" })
  {
    const CommandRun run = RunDemo({ "--tolerance", tolerance, "--max-iterations", "30", "-q" });
    EXPECT_EQ(run.Code, 0) << tolerance << ": " << run.Err;
    EXPECT_NE(run.Out.find("converged after"), std::string::npos) << tolerance << ": " << run.Out;
  }
}

TEST(DemoCommand, BadLandmarkFileFailsNamingFileAndLine)
{
  const auto directory = foldfree::testing::TestOutputDirectory("DemoCommand.BadFile");
  const std::string landmarks = (directory / "bad.csv").string();
  std::ofstream(landmarks) << "fixed_x,fixed_y,moving_x,moving_y\n0,0,1,1\n10,0,x,0\n";
  const std::string report = (directory / "report.json").string();
  CommandRun run = RunDemo({ "--landmarks", landmarks, "--report", report });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("bad.csv' line 3: column 'moving_x'"), std::string::npos) << run.Err;
  EXPECT_FALSE(std::filesystem::exists(report));

  // Coincident landmarks: named by index, no report written.
  std::ofstream(landmarks, std::ios::trunc) << "fixed_x,fixed_y,moving_x,moving_y\n0,0,1,1\n10,0,10,1\n0,10,0,11\n"
                                               "10,0,12,3\n";
  run = RunDemo({ "--landmarks", landmarks, "--report", report });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("points 2 and 4 coincide"), std::string::npos) << run.Err;
  EXPECT_FALSE(std::filesystem::exists(report));
}

TEST(DemoCommand, NeverOverwritesWithoutForceAndLeavesNoPartialReport)
{
  const auto directory = foldfree::testing::TestOutputDirectory("DemoCommand.Overwrite");
  const std::string report = (directory / "report.json").string();
  std::ofstream(report) << "keep me\n";
  CommandRun run = RunDemo({ "--grid-size", "9", "--quiet", "--report", report });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("already exists"), std::string::npos) << run.Err;
  EXPECT_EQ(foldfree::testing::ReadText(report), "keep me\n");

  run = RunDemo({ "--grid-size", "9", "--quiet", "--report", report, "--force" });
  EXPECT_EQ(run.Code, foldfree::ExitSuccess) << run.Err;
  EXPECT_NE(foldfree::testing::ReadText(report).find("\"converged\": true"), std::string::npos);

  const std::string unwritable = (directory / "missing-folder" / "report.json").string();
  run = RunDemo({ "--grid-size", "9", "--quiet", "--report", unwritable });
  EXPECT_EQ(run.Code, foldfree::ExitFailure);
  EXPECT_NE(run.Err.find("does not exist"), std::string::npos) << run.Err;
  EXPECT_FALSE(std::filesystem::exists(unwritable));
}

TEST(DemoCommand, ReportsTargetsNotReachedWithoutRerouting)
{
  // With rerouting off the swap stalls (thesis Fig. 4-4): exit 1 and an honest residual, still no fold.
  const auto directory = foldfree::testing::TestOutputDirectory("DemoCommand.NoReroute");
  const std::string report = (directory / "report.json").string();
  const CommandRun run =
    RunDemo({ "--grid-size", "15", "--quiet", "--no-reroute", "--max-iterations", "300", "--report", report });
  EXPECT_EQ(run.Code, foldfree::ExitFailure) << run.Out;
  EXPECT_NE(run.Out.find("NOT converged"), std::string::npos) << run.Out;
  std::ifstream file(report);
  const nlohmann::json json = nlohmann::json::parse(file);
  FOLDFREE_EXPECT_REPORT_VALID(report);
  EXPECT_FALSE(json.at("solve").at("converged").get<bool>());
  EXPECT_GT(json.at("constraints").at("max_residual").get<double>(), 1.0);
  EXPECT_GT(json.at("quality").at("min_det_j").get<double>(), 0.0);
}
