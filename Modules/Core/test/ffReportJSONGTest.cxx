#include "ffReportJSON.h"
#include "ffReportSchemaTesting.h"
#include "ffTestingHelpers.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

using namespace foldfree;

TEST(ReportJSON, IterationRecordHasEveryKeyAndNonFiniteBecomesNull)
{
  IterationRecord record;
  record.Iteration = 3;
  record.StepLength = 0.25;
  record.StepLengthBound = std::numeric_limits<double>::infinity();
  record.Residual = 1.5;
  record.MinimumStepDeterminant = 0.5;
  record.ReroutedPairs = 2;
  record.LimitedBy = "det J";
  record.Seconds = 0.125;
  const nlohmann::json json = ToJSON(record);
  EXPECT_EQ(json.at("iteration"), 3);
  EXPECT_EQ(json.at("delta"), 0.25);
  EXPECT_TRUE(json.at("delta_bound").is_null());
  EXPECT_EQ(json.at("residual"), 1.5);
  EXPECT_EQ(json.at("min_step_det"), 0.5);
  EXPECT_EQ(json.at("rerouted_pairs"), 2);
  EXPECT_EQ(json.at("limited_by"), "det J");
  EXPECT_EQ(json.at("seconds"), 0.125);
}

TEST(ReportJSON, ConstraintReportTakesTheLargestResidualAndANaNWins)
{
  ConstraintReport constraints;
  constraints.Residuals = { 0.5, 2.0, 1.0 };
  EXPECT_EQ(constraints.ToJSON().at("max_residual"), 2.0);
  EXPECT_EQ(constraints.ToJSON().at("count"), 3);
  constraints.Residuals.push_back(std::numeric_limits<double>::quiet_NaN());
  // A residual that is not a number must not hide behind the others' maximum.
  EXPECT_TRUE(constraints.ToJSON().at("max_residual").is_null());
  EXPECT_TRUE(constraints.ToJSON().at("residuals").at(3).is_null());
  EXPECT_EQ(ConstraintReport{}.ToJSON().at("max_residual"), 0.0);
}

TEST(ReportJSON, AReportBuiltFromThePiecesValidatesAndALegacyKeyDoesNot)
{
  nlohmann::json report = ReportEnvelope("tetwarp", "0.1.0");
  report["inputs"]["mesh"] = "in.vtu";
  report["outputs"]["mesh"] = "out.vtu";
  report["seconds"]["total"] = 1.0;
  SolveReport solve;
  solve.Kernel = "biharmonic";
  solve.SafetyFactor = 0.9;
  solve.Tolerance = 1e-3;
  solve.Converged = true;
  solve.StopReason = "converged";
  solve.Iterations.resize(2);
  report["solve"] = solve.ToJSON();
  report["constraints"] = ConstraintReport{ { 1e-4 } }.ToJSON();
  report["quality"] = QualityReport{ "tetrahedron", 10, 0, 0.5, 2.0, "element volume ratio" }.ToJSON();
  EXPECT_EQ(report["solve"]["iteration_count"], 2);

  const std::filesystem::path folder = foldfree::testing::TestOutputDirectory("ReportJSON");
  const std::string path = (folder / "valid.json").string();
  std::ofstream(path) << report.dump(2);
  FOLDFREE_EXPECT_REPORT_VALID(path);

  report["tolerance_mm"] = 1e-3;
  const std::string legacyPath = (folder / "legacy.json").string();
  std::ofstream(legacyPath) << report.dump(2);
  EXPECT_NE(foldfree::testing::ReportSchemaViolations(legacyPath).find("tolerance_mm"), std::string::npos);

  report.erase("tolerance_mm");
  report.erase("quality");
  std::ofstream(legacyPath) << report.dump(2);
  EXPECT_NE(foldfree::testing::ReportSchemaViolations(legacyPath).find("'quality' is a required property"),
            std::string::npos);
}
