#pragma once

#include "ffPointMatrix.h"

#include <string>

namespace foldfree
{

/** Positional constraints of a 2-D deformation: where a point is and where it must go (pixel or mesh units). */
struct PlanarConstraints
{
  PointMatrix<2> Sources;
  PointMatrix<2> Targets;
};

/** Reads a CSV with header `x,y,target_x,target_y` (any column order, extra columns ignored; blank lines and lines
 * starting with # skipped). Throws InputError beginning with "constraints file 'PATH'" and naming the line and field:
 * a missing file, a missing column, a field that is not a finite number, no rows. */
PlanarConstraints
ReadPlanarConstraints(const std::string & path);

} // namespace foldfree
