#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace foldfree
{

/** `foldfree magnify`: the image and video magnifier of thesis Sec. 5.3. */
int
RunMagnifyCommand(const std::vector<std::string> & args, std::ostream & out, std::ostream & err);

} // namespace foldfree
