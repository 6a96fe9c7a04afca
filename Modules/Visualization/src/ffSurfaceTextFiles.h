#pragma once

#include "ffTriangleSurface.h"

#include <ostream>
#include <string>

namespace foldfree::detail
{

/** Reads an Object File Format (.off) surface by hand, since VTK 9.1 has no reader for it. The header is `OFF`, or
 * `COFF`/`NOFF`/`CNOFF`/`STOFF`... whose vertex lines carry colours, normals or texture coordinates after x y z (those
 * extra numbers are skipped); `4OFF`, `nOFF` and binary OFF are refused. Comments run from '#' to the end of the line.
 * The counts `#V #F [#E]` follow the header (on its line or the next), then one vertex per line and one face per line
 * (`3 a b c`, optionally followed by a colour). Throws InputError beginning with `path` naming the line. */
TriangleSurface
ReadOFF(const std::string & path);

/** Reads a PLY surface (ASCII, binary little- or big-endian) by hand, as vtkPLYReader crashes on malformed files: the
 * header against the PLY grammar, a `vertex` element with properties x, y, z (any numeric type; other properties
 * skipped), a `face` element with the integer list `vertex_indices` (or `vertex_index`) of three corners each, other
 * elements skipped. Every count is bounded by the file's size before anything is allocated. Throws InputError
 * beginning with `path`, naming the line (ASCII) and the 1-based element. */
TriangleSurface
ReadPLY(const std::string & path);

/** Writes `surface` as OFF with every coordinate in the shortest form that reads back to the same double. */
void
WriteOFF(std::ostream & stream, const TriangleSurface & surface);

/** Writes `surface` as Wavefront OBJ (`v x y z`, `f a b c` with 1-based indices), coordinates as in WriteOFF. Written
 * here rather than with vtkOBJWriter for the full precision of every coordinate. */
void
WriteOBJ(std::ostream & stream, const TriangleSurface & surface);

} // namespace foldfree::detail
