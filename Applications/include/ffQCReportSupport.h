#pragma once
// What every subcommand's --qc-report shares: the summary rows taken from the run's JSON report (so the page and the
// JSON cannot disagree), the verdict line, the path checks and the staged write.
#include "ffCommand.h"
#include "ffQCReport.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace foldfree
{

/** A summary row: a JSON pointer into the report, its label and the unit shown after a number. */
struct QCSummaryField
{
  std::string Pointer;
  std::string Label;
  std::string Unit;
};

/** Adds a row for every field present in `report` (absent fields are left out; null ones read n/a). */
void
AddSummaryFromReport(QCReport & page, const nlohmann::json & report, const std::vector<QCSummaryField> & fields);

/** The verdict, the page's first line: "FOLDS: " + `failures` when failures > 0 (and "NOT CONVERGED either" when so),
 * else "NOT CONVERGED: " + `notConverged` when not converged, else "Converged, no folds: " + `good`. */
void
SetRunVerdict(QCReport & page,
              bool converged,
              double failures,
              const std::string & failuresText,
              const std::string & good,
              const std::string & notConverged);

/** The verdict and the rows every solve's report has (solve, constraints, quality, seconds, version): converged,
 * iterations, stop reason, the largest residual in `unit`, the tolerance, the elements and how many fold, the range of
 * det J or of the element ratio, the total time; `extra` rows follow. */
void
AddSolveSummary(QCReport & page,
                const nlohmann::json & report,
                const std::string & unit,
                const std::vector<QCSummaryField> & extra);

/** /constraints/residuals of the report (null, a residual that was not finite, as NaN). */
Eigen::VectorXd
ReportResiduals(const nlohmann::json & report);

/** The JSON value at `pointer` as a number, or NaN when absent or not a number. */
double
ReportNumber(const nlohmann::json & report, const std::string & pointer);

/** Fails (InputError naming --qc-report) before any work: the page must be an .html or .htm file, not existing
 * unless `overwrite`. */
void
CheckQCReportPath(const std::string & path, bool overwrite);

/** Writes the page staged (moved into place with the other outputs) and returns its size in bytes. */
std::size_t
WriteQCReport(const QCReport & page, const std::string & path, StagedOutputs & staged);

/** WriteQCReport, then records the page in `report`: outputs.qc_report, qc_report_bytes and seconds.qc_report (the
 * time since `start`). */
void
WriteQCReport(const QCReport & page,
              const std::string & path,
              nlohmann::json & report,
              std::chrono::steady_clock::time_point start,
              StagedOutputs & staged);

/** The --qc-report option's help text for a command. */
std::string
QCReportHelp(const std::string & what);

} // namespace foldfree
