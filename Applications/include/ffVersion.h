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

/** Where the bundled data (Landmarks/...) is: $FOLDFREE_DATA_DIR when set, else <prefix>/share/foldfree next to the
 * running executable (<prefix>/bin/foldfree; the build tree links build/share/foldfree to the checkout's Data), so the
 * binary carries no path of the machine it was built on. A missing file under it is reported by whoever reads it. */
std::string
DataDirectory();

} // namespace foldfree
