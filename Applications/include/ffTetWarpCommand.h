#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree tetwarp`: tetrahedralize closed surfaces or a label region with TetGen (or read a tetrahedral mesh) and
 * deform it onto landmarks without inverting any tetrahedron. */
int
RunTetWarpCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
