#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree warp`: warps a moving image onto landmark pairs with a map whose Jacobian determinant is positive at
 * every output voxel; writes the warped image and, on request, the displacement field, its inverse, the Jacobian
 * determinant image, the map (JSON) and a JSON report. */
int
RunWarpCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
