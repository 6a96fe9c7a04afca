#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree partition`: the normalized-cut partition of a deformed mesh pair into stretch / compression / undeformed
 * regions (thesis Sec. 6.3), written as per-face cell data of a .vtp. */
int
RunPartitionCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

/** `foldfree smooth`: tangent-plane smoothing (thesis Sec. 6.4.2) or implicit curvature flow of a triangle mesh. */
int
RunSmoothCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

/** `foldfree skinslide`: skin sliding of a deformed mesh pair (thesis Ch. 6 Sec. 6.2). */
int
RunSkinSlideCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
