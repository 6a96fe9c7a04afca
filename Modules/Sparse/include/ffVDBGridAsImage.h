#pragma once

// A sparse grid written as a dense ITK image file (a sparse result for tools that read no .vdb).
#include <openvdb/openvdb.h>

#include <string>

namespace foldfree
{

/** Writes a sparse grid (float, double or int32) as a dense image over its active bounding box, in the grid's value
 * type. `stagedPath` is written, `finalPath` names it in errors. Throws InputError for other grid types. */
void
WriteGridAsImage(const openvdb::GridBase & grid, const std::string & stagedPath, const std::string & finalPath);

} // namespace foldfree
