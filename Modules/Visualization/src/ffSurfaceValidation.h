#pragma once

#include "ffTriangleSurface.h"

#include <string>

namespace foldfree::detail
{

/** Throws InputError, its message beginning with `context` (a path or a function name), when a corner index of
 * `surface` is outside 0..#V-1 or a vertex coordinate is NaN or infinite. */
void
ValidateSurfaceGeometry(const TriangleSurface & surface, const std::string & context);

/** ValidateSurfaceGeometry, and also every array of PointData (CellData) has #V (#T) rows, at least one column and a
 * name of its own (VTK keeps one array per name, so a repeated name would lose data silently). Array values may be
 * NaN: VTK files hold them, and a per-vertex measure may be undefined somewhere. */
void
ValidateSurface(const TriangleSurface & surface, const std::string & context);

/** True when two corners of triangle `t` are the same vertex. */
inline bool
HasRepeatedCorner(const TriangleSurface & surface, Eigen::Index t)
{
  const auto corners = surface.Triangles.row(t);
  return corners(0) == corners(1) || corners(1) == corners(2) || corners(2) == corners(0);
}

} // namespace foldfree::detail
