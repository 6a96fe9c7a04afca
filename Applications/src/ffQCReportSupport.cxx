#include "ffQCReportSupport.h"

#include "ffFileExtension.h"
#include "ffImageCommandSupport.h"
#include "ffInputError.h"

#include <cmath>
#include <limits>

namespace foldfree
{

namespace
{

/** The row's text and exact value: numbers with 4 significant digits and their unit, and in full (the shortest text
 * that reads back to the same double, as the JSON holds it); booleans as yes/no and true/false. */
std::pair<std::string, std::string>
FormatField(const nlohmann::json & value, const std::string & unit)
{
  if (value.is_boolean())
  {
    return { value.get<bool>() ? "yes" : "no", value.get<bool>() ? "true" : "false" };
  }
  if (value.is_number_integer() || value.is_number_unsigned())
  {
    const std::string text = value.dump();
    return { text + (unit.empty() ? "" : " " + unit), text };
  }
  if (value.is_number())
  {
    const double number = value.get<double>();
    return { FormatNumber(number, 4) + (unit.empty() ? "" : " " + unit), FormatExact(number) };
  }
  if (value.is_string())
  {
    return { value.get<std::string>(), value.get<std::string>() };
  }
  if (value.is_null())
  {
    return { "n/a", "null" };
  }
  return { value.dump(), value.dump() };
}

} // namespace

void
AddSummaryFromReport(QCReport & page, const nlohmann::json & report, const std::vector<QCSummaryField> & fields)
{
  for (const QCSummaryField & field : fields)
  {
    const nlohmann::json::json_pointer pointer(field.Pointer);
    if (!report.contains(pointer))
    {
      continue;
    }
    const auto [shown, exact] = FormatField(report.at(pointer), field.Unit);
    page.AddSummary(field.Pointer, field.Label, shown, exact);
  }
}

void
SetRunVerdict(QCReport & page,
              bool converged,
              double failures,
              const std::string & failuresText,
              const std::string & good,
              const std::string & notConverged)
{
  if (failures > 0)
  {
    page.SetVerdict(false, "FOLDS: " + failuresText + (converged ? "" : "; NOT CONVERGED either"));
  }
  else if (!converged)
  {
    page.SetVerdict(false, "NOT CONVERGED: " + notConverged);
  }
  else
  {
    page.SetVerdict(true, "Converged, no folds: " + good);
  }
}

void
AddSolveSummary(QCReport & page,
                const nlohmann::json & report,
                const std::string & unit,
                const std::vector<QCSummaryField> & extra)
{
  const double residual = ReportNumber(report, "/constraints/max_residual");
  const double tolerance = ReportNumber(report, "/solve/tolerance");
  const double folded = ReportNumber(report, "/quality/folded");
  const std::string singular = report.value(nlohmann::json::json_pointer("/quality/element"), std::string("element"));
  const std::string element = singular == "tetrahedron"  ? "tetrahedra"
                              : singular == "grid_point" ? "grid points"
                                                         : singular + "s";
  const std::string range = FormatNumber(ReportNumber(report, "/quality/min_det_j"), 3) + " to " +
                            FormatNumber(ReportNumber(report, "/quality/max_det_j"), 3);
  const std::string in = unit.empty() ? "" : " " + unit;
  SetRunVerdict(page,
                report.value(nlohmann::json::json_pointer("/solve/converged"), false),
                folded,
                FormatNumber(folded, 10) + " of " + FormatNumber(ReportNumber(report, "/quality/elements"), 10) + " " +
                  element + " fold (det J or ratio from " + range + ")",
                "every constraint within " + FormatNumber(residual, 3) + in + " (tolerance " +
                  FormatNumber(tolerance, 3) + in + "), 0 folded " + element + " (det J or ratio from " + range + ")",
                "the constraints were not all reached (largest residual " + FormatNumber(residual, 3) + in +
                  ", tolerance " + FormatNumber(tolerance, 3) + in + "); 0 folded " + element);
  std::vector<QCSummaryField> fields{ { "/solve/converged", "Converged", "" },
                                      { "/solve/stop_reason", "Stop reason", "" },
                                      { "/solve/iteration_count", "Iterations", "" },
                                      { "/constraints/count", "Constraints", "" },
                                      { "/constraints/max_residual", "Largest constraint residual", unit },
                                      { "/solve/tolerance", "Tolerance", unit },
                                      { "/quality/elements", "Elements checked", "" },
                                      { "/quality/element", "Element", "" },
                                      { "/quality/folded", "Folded (inverted) elements", "" },
                                      { "/quality/min_det_j", "Smallest det J / element ratio", "" },
                                      { "/quality/max_det_j", "Largest det J / element ratio", "" },
                                      { "/quality/measure", "Measured as", "" },
                                      { "/solve/kernel", "Kernel", "" } };
  fields.insert(fields.end(), extra.begin(), extra.end());
  fields.push_back({ "/seconds/total", "Time: total before this page", "s" });
  fields.push_back({ "/version", "FoldFree version", "" });
  AddSummaryFromReport(page, report, fields);
}

double
ReportNumber(const nlohmann::json & report, const std::string & pointer)
{
  const nlohmann::json::json_pointer at(pointer);
  if (!report.contains(at) || !report.at(at).is_number())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return report.at(at).get<double>();
}

Eigen::VectorXd
ReportResiduals(const nlohmann::json & report)
{
  const nlohmann::json::json_pointer at("/constraints/residuals");
  if (!report.contains(at) || !report.at(at).is_array())
  {
    return {};
  }
  const nlohmann::json & residuals = report.at(at);
  Eigen::VectorXd values(Eigen::Index(residuals.size()));
  for (std::size_t k = 0; k < residuals.size(); ++k)
  {
    values[Eigen::Index(k)] =
      residuals[k].is_number() ? residuals[k].get<double>() : std::numeric_limits<double>::quiet_NaN();
  }
  return values;
}

void
CheckQCReportPath(const std::string & path, bool overwrite)
{
  if (path.empty())
  {
    return;
  }
  const std::string extension = LowerCaseExtension(path);
  if (extension != ".html" && extension != ".htm")
  {
    throw InputError("--qc-report '" + path + "': the page is written as HTML; name it .html or .htm");
  }
  CheckOutputPath(path, overwrite, "--qc-report");
}

std::size_t
WriteQCReport(const QCReport & page, const std::string & path, StagedOutputs & staged)
{
  const std::string html = page.HTML();
  WriteText(staged.Stage(path), html, path);
  return html.size();
}

void
WriteQCReport(const QCReport & page,
              const std::string & path,
              nlohmann::json & report,
              std::chrono::steady_clock::time_point start,
              StagedOutputs & staged)
{
  report["outputs"]["qc_report"] = path;
  report["qc_report_bytes"] = WriteQCReport(page, path, staged);
  report["seconds"]["qc_report"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string
QCReportHelp(const std::string & what)
{
  return "Write one self-contained HTML page (pictures inlined, no network needed) to look at the result: the "
         "verdict first, the figures of the JSON report, " +
         what + "; opens in any browser";
}

} // namespace foldfree
