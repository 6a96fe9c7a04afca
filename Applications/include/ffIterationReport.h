#pragma once

// warp's progress line of a solve step (the report's records are Core's ffReportJSON.h).
#include "ffFoldoverFreeDeformation.h"

#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace foldfree
{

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
