#pragma once

#include <string>

namespace foldfree
{

/** e.g. "0.1.0". */
std::string
VersionString();

/** FoldFree's version and those of the libraries it was built with and the compiler (elastix's
 * --extended-version). */
std::string
ExtendedVersionString();

} // namespace foldfree
