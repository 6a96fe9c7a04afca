#pragma once

#include "ffPointMatrix.h"

namespace foldfree
{

/** The `perAxis`^VDimension points of a regular grid from `low` to `high` (both included) on each axis, the first
 * axis varying fastest (ITK's buffer order).
 * @param[in] perAxis  points per axis, >= 2
 */
template <unsigned int VDimension>
PointMatrix<VDimension>
RegularGrid(const VectorType<VDimension> & low, const VectorType<VDimension> & high, int perAxis)
{
  Eigen::Index count = 1;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    count *= perAxis;
  }
  const VectorType<VDimension> step = (high - low) / double(perAxis - 1);
  PointMatrix<VDimension> grid(count, VDimension);
  for (Eigen::Index k = 0; k < count; ++k)
  {
    Eigen::Index rest = k;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      grid(k, d) = low(d) + step(d) * static_cast<double>(rest % perAxis);
      rest /= perAxis;
    }
  }
  return grid;
}

} // namespace foldfree
