#pragma once

// The per-iteration records of a solve as the JSON reports of warp and tetwarp write them, and warp's progress line.
#include "ffFoldoverFreeDeformation.h"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace foldfree
{

/** One object per step: iteration, delta, delta_bound, `residualKey` (the residual to the final targets),
 * min_step_det, rerouted_pairs, seconds. */
inline nlohmann::json
IterationRecordsJSON(const std::vector<IterationRecord> & records, const char * residualKey)
{
  nlohmann::json list = nlohmann::json::array();
  for (const IterationRecord & record : records)
  {
    list.push_back({ { "iteration", record.Iteration },
                     { "delta", record.StepLength },
                     { "delta_bound", record.StepLengthBound },
                     { residualKey, record.Residual },
                     { "min_step_det", record.MinimumStepDeterminant },
                     { "rerouted_pairs", record.ReroutedPairs },
                     { "seconds", record.Seconds } });
  }
  return list;
}

/** The progress line of a warp step: delta, the landmark residual (mm), the step's smallest det, rerouted pairs
 * when there are any, and its time. */
inline std::string
WarpIterationLine(const IterationRecord & record)
{
  std::ostringstream line;
  line << "  iteration " << std::setw(3) << record.Iteration << ": delta " << std::fixed << std::setprecision(4)
       << record.StepLength << ", landmark residual " << std::scientific << std::setprecision(3) << record.Residual
       << " mm, min det(step) " << std::fixed << std::setprecision(4) << record.MinimumStepDeterminant;
  if (record.ReroutedPairs)
  {
    line << ", rerouted pairs " << record.ReroutedPairs;
  }
  line << ", " << std::setprecision(2) << record.Seconds << " s";
  return line.str();
}

} // namespace foldfree
