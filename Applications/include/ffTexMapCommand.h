#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree texmap`: constrained texture mapping of a disk-like triangle mesh without a flipped triangle. */
int
RunTexMapCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
