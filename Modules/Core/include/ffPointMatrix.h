#pragma once

#include <Eigen/Core>

namespace foldfree
{

/** #points by VDimension coordinates, one point per row (row-major so that a point is contiguous). */
template <unsigned int VDimension>
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, static_cast<int>(VDimension), Eigen::RowMajor>;

/** A point, a displacement or one row of a gradient. */
template <unsigned int VDimension>
using VectorType = Eigen::Matrix<double, static_cast<int>(VDimension), 1>;

/** A Jacobian or a displacement gradient: entry (i, j) is d u_i / d x_j. */
template <unsigned int VDimension>
using SquareMatrixType = Eigen::Matrix<double, static_cast<int>(VDimension), static_cast<int>(VDimension)>;

/** A dimension-free, copy-free view of a PointMatrix, for interfaces shared by 2-D and 3-D code. */
using PointMatrixRef = Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

} // namespace foldfree
