#pragma once

// The per-iteration records of a solve as the JSON reports of warp and tetwarp write them.
#include "ffFoldoverFreeDeformation.h"

#include <nlohmann/json.hpp>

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

} // namespace foldfree
