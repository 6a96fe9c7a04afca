#pragma once
// The --qc-report pages of the image commands. Each is built from the command's JSON report (the page's summary rows
// name the field they show) and the volumes it has in memory, and is written staged with the other outputs.
#include "ffCommand.h"
#include "ffVolumeQCReport.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>

namespace foldfree
{

/** A 3-D warp: the verdict, the summary, the landmark table, slices through each landmark and through the smallest
 * det J before (`moving`) and after (`warped`), the det J histogram and the 3-D view of where the map expands and
 * compresses. Records the page in `report` (WriteQCReport). */
void
WriteWarpQCReport(const std::string & path,
                  nlohmann::json & report,
                  std::chrono::steady_clock::time_point start,
                  const ScalarVolume & moving,
                  const ScalarVolume & warped,
                  const ScalarVolume & jacobian,
                  const VolumeQCLandmarks & landmarks,
                  StagedOutputs & staged);

/** A measured 3-D field: the verdict (FOLDS when either test finds a fold), the summary, slices through the smallest
 * det J, the histogram and the 3-D view. Records the page in `report` (WriteQCReport). */
void
WriteJacobianQCReport(const std::string & path,
                      nlohmann::json & report,
                      std::chrono::steady_clock::time_point start,
                      const ScalarVolume & jacobian,
                      StagedOutputs & staged);

} // namespace foldfree
