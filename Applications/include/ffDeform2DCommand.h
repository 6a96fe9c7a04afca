#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree deform2d`: foldover-free deformation of a 2-D image, triangle mesh or shape onto positional constraints
 * (thesis Ch. 5). */
int
RunDeform2DCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
