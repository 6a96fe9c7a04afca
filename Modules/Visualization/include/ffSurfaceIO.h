#pragma once

#include "ffTriangleSurface.h"

#include <string>

namespace foldfree
{

/** Reads a triangle surface; the format comes from the extension (case-insensitive): `.off` (Object File Format,
 * read here since VTK 9.1 has no reader for it), `.stl` (ASCII or binary; coincident corners are merged), `.ply`,
 * `.obj`, `.vtp` (VTK XML PolyData, with its numeric point and cell arrays; triangle strips are split into their
 * triangles, each with the strip's cell values). Faces with more than three corners, lines and vertices are refused
 * rather than silently triangulated or dropped.
 * Throws InputError with a message beginning with `path`: unknown extension (listing the supported ones), missing
 * or unreadable file, malformed header or number (naming the line for .off), NaN/Inf coordinates, a corner index
 * out of range, a non-triangle face (naming it), no triangles. */
TriangleSurface
ReadSurface(const std::string & path);

/** Writes `surface` in the format of the extension of `path`: `.vtp` (binary, with PointData and CellData), `.stl`
 * (binary, float), `.ply` (binary, float), `.obj`, `.off` (text, every coordinate in the shortest form that reads back
 * exactly). The file is written beside `path` under a temporary name with the same extension and renamed into place,
 * after the surface was validated: on InputError (message beginning with `path`) nothing is left behind. Throws for:
 * unknown extension, indices out of range, NaN/Inf coordinates, no triangles, array row counts that do not match or
 * arrays without a name of their own (NaN array values are written), an unwritable folder. */
void
WriteSurface(const std::string & path, const TriangleSurface & surface);

} // namespace foldfree
