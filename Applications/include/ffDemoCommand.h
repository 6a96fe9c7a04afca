#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree demo`: deforms a regular 3-D grid with a landmark pair file (by default the bundled
 * Data/Landmarks/demo-swap-3d.csv), prints iterations, step lengths, residuals and min det J, compares with a
 * one-shot RBF, and optionally writes a JSON report. */
int
RunDemoCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
