#pragma once

// The pieces every FoldFree report shares (Documentation/foldfree-report.schema.json, "foldfree-report/1"): one
// envelope, one shape for a solve, its constraints and the quality of the map, so that a key means the same thing in
// every command. Results serialise themselves with ToJSON() built from these.
#include "ffFoldoverFreeDeformation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace foldfree
{

/** The schema every report names in "report_schema"; the number changes when a key changes meaning. */
inline constexpr const char * ReportSchemaIdentifier = "foldfree-report/1";

/** A JSON number, or null for NaN/inf (JSON has neither; nlohmann would write null silently anyway). */
inline nlohmann::json
ReportNumber(double value)
{
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

/** The envelope: report_schema, command, version, and empty inputs, outputs and seconds objects to fill. */
inline nlohmann::json
ReportEnvelope(const std::string & command, const std::string & version)
{
  return { { "report_schema", ReportSchemaIdentifier },
           { "command", command },
           { "version", version },
           { "inputs", nlohmann::json::object() },
           { "outputs", nlohmann::json::object() },
           { "seconds", nlohmann::json::object() } };
}

/** One step of an iterative solve: iteration, delta, delta_bound (Eq. 4.15 before clamping), residual (to the final
 * targets, in the points' unit), min_step_det, rerouted_pairs, limited_by, seconds. */
inline nlohmann::json
ToJSON(const IterationRecord & record)
{
  return { { "iteration", record.Iteration },
           { "delta", ReportNumber(record.StepLength) },
           { "delta_bound", ReportNumber(record.StepLengthBound) },
           { "residual", ReportNumber(record.Residual) },
           { "min_step_det", ReportNumber(record.MinimumStepDeterminant) },
           { "rerouted_pairs", record.ReroutedPairs },
           { "limited_by", record.LimitedBy },
           { "seconds", ReportNumber(record.Seconds) } };
}

inline nlohmann::json
IterationRecordsJSON(const std::vector<IterationRecord> & records)
{
  nlohmann::json list = nlohmann::json::array();
  for (const IterationRecord & record : records)
  {
    list.push_back(ToJSON(record));
  }
  return list;
}

/** What a report says of an iterative solve: the settings that shaped it and how it ended. */
struct SolveReport
{
  std::string Kernel;
  double SafetyFactor{ 0.0 };
  double Tolerance{ 0.0 };
  /** Unit of Tolerance and of every residual: "mm", "pixel", "uv" or "model" (the mesh's own coordinates). */
  std::string Unit{ "model" };
  bool Converged{ false };
  std::string StopReason;
  unsigned int ReroutedPairs{ 0 };
  std::vector<IterationRecord> Iterations;

  /** "solve": kernel, safety_factor, tolerance, unit, converged, stop_reason, rerouted_pairs, iteration_count,
   * iterations (records). */
  nlohmann::json
  ToJSON() const
  {
    return { { "kernel", Kernel },
             { "safety_factor", ReportNumber(SafetyFactor) },
             { "tolerance", ReportNumber(Tolerance) },
             { "unit", Unit },
             { "converged", Converged },
             { "stop_reason", StopReason },
             { "rerouted_pairs", ReroutedPairs },
             { "iteration_count", Iterations.size() },
             { "iterations", IterationRecordsJSON(Iterations) } };
  }
};

/** The positional constraints (landmarks, constrained vertices, handles) and how close each ended to its target. */
struct ConstraintReport
{
  /** Per constraint |C_i - C_i*|, in the solve's unit. */
  std::vector<double> Residuals;

  /** The largest residual, 0 without constraints; a residual that is not finite wins (it must not hide behind the
   * others' maximum). */
  double
  MaximumResidual() const
  {
    double largest = 0.0;
    for (double residual : Residuals)
    {
      if (!std::isfinite(residual))
      {
        return residual;
      }
      largest = std::max(largest, residual);
    }
    return largest;
  }

  /** "constraints": count, max_residual, residuals. */
  nlohmann::json
  ToJSON() const
  {
    nlohmann::json residuals = nlohmann::json::array();
    for (double residual : Residuals)
    {
      residuals.push_back(ReportNumber(residual));
    }
    return { { "count", Residuals.size() },
             { "max_residual", ReportNumber(MaximumResidual()) },
             { "residuals", residuals } };
  }
};

/** Whether the written map folds anywhere, as measured on what was written: its elements (voxels, triangles,
 * tetrahedra, grid points), how many fold (det J <= 0 or an inverted element), and the range of det J (or of the
 * elements' area/volume ratio where that is what the command measures; Measure says which). */
struct QualityReport
{
  /** "voxel", "triangle", "tetrahedron" or "grid_point". */
  std::string Element;
  std::size_t Elements{ 0 };
  std::size_t Folded{ 0 };
  double MinimumDeterminant{ 1.0 };
  double MaximumDeterminant{ 1.0 };
  /** How det J was measured, e.g. "central differences of the written field", "element volume ratio". */
  std::string Measure;

  /** "quality": element, elements, folded, min_det_j, max_det_j, measure. */
  nlohmann::json
  ToJSON() const
  {
    return { { "element", Element },
             { "elements", Elements },
             { "folded", Folded },
             { "min_det_j", ReportNumber(MinimumDeterminant) },
             { "max_det_j", ReportNumber(MaximumDeterminant) },
             { "measure", Measure } };
  }
};

} // namespace foldfree
