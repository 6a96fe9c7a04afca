#pragma once

#include "ffPointMatrix.h"

#include <string_view>

namespace foldfree
{

/** Checks that constraint points can carry an RBF interpolant with affine part (Eq. 4.5): at least
 * VDimension + 1 points, all coordinates finite, no two points coincident, and not all on one line (2D) or
 * plane (3D), since the affine block of K is then singular. Throws InputError naming `role` (e.g. "source
 * landmarks") and the offending points by 1-based index (the row of a landmark file without its header).
 * @param[in] points  #C by VDimension constraint points
 * @param[in] role    what the points are, for the message
 */
template <unsigned int VDimension>
void
ValidateConstraintPoints(const PointMatrix<VDimension> & points, std::string_view role);

/** Checks that source and target sets have the same number of points and validates both with
 * ValidateConstraintPoints: the iteration's constraint points approach the targets, so coincident or
 * degenerate targets would make K singular on the way (and two points cannot go to one place bijectively).
 */
template <unsigned int VDimension>
void
ValidateConstraintPairs(const PointMatrix<VDimension> & source, const PointMatrix<VDimension> & target);

} // namespace foldfree

#include "ffConstraintValidation.hxx"
