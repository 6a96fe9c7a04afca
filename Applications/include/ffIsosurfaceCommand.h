#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree isosurface`: the surface of a label region or a threshold of a volume, its topology and
 * self-intersection numbers, optionally coloured by a scalar volume and rendered to a PNG. */
int
RunIsosurfaceCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
