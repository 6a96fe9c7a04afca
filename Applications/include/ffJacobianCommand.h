#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree jacobian`: Jacobian determinant, folded voxels (central differences and the digital-diffeomorphism
 * test) and SDlogJ of a displacement field written by any tool (ITK convention, LPS mm). */
int
RunJacobianCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
