#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree transform-points`: maps a point file through a map saved by `foldfree warp --transform` or through
 * its inverse. */
int
RunTransformPointsCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
