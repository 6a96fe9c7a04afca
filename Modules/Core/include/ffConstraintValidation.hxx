#pragma once

#include "ffConstraintValidation.h"
#include "ffInputError.h"

#include <Eigen/SVD>

#include <cmath>
#include <sstream>
#include <string>

namespace foldfree
{

template <unsigned int VDimension>
void
ValidateConstraintPoints(const PointMatrix<VDimension> & points, std::string_view role)
{
  const Eigen::Index count = points.rows();
  if (count < static_cast<Eigen::Index>(VDimension) + 1)
  {
    std::ostringstream message;
    message << role << ": " << count << " points given, a " << VDimension << "-D deformation with an affine part needs"
            << " at least " << VDimension + 1 << " that do not lie on one " << (VDimension == 2 ? "line" : "plane");
    throw InputError(message.str());
  }
  for (Eigen::Index i = 0; i < count; ++i)
  {
    if (!points.row(i).allFinite())
    {
      std::ostringstream message;
      message << role << ": point " << i + 1 << " has a coordinate that is NaN or infinite (" << points.row(i) << ")";
      throw InputError(message.str());
    }
    // Beyond this, the kernel's r^3 terms overflow and the others are lost below its precision: the points would
    // be called coincident, which they are not.
    constexpr double largest = 1e12;
    if (points.row(i).cwiseAbs().maxCoeff() > largest)
    {
      std::ostringstream message;
      message << role << ": point " << i + 1 << " has a coordinate beyond 1e12 (" << points.row(i)
              << "): no image or mesh is that large; a unit or export error?";
      throw InputError(message.str());
    }
  }
  const VectorType<VDimension> lower = points.colwise().minCoeff().transpose();
  const VectorType<VDimension> upper = points.colwise().maxCoeff().transpose();
  const double scale = (upper - lower).norm();
  // Closer than this, K's rows are equal to working precision.
  const double coincidence = 1e-9 * scale;
  for (Eigen::Index i = 0; i < count; ++i)
  {
    for (Eigen::Index j = 0; j < i; ++j)
    {
      if ((points.row(i) - points.row(j)).norm() <= coincidence)
      {
        std::ostringstream message;
        message << role << ": points " << j + 1 << " and " << i + 1 << " coincide (" << points.row(i)
                << "); each constraint point must be distinct";
        throw InputError(message.str());
      }
    }
  }
  // P = [C, 1] has full column rank iff the centred points span all VDimension directions.
  const VectorType<VDimension> centroid = points.colwise().mean().transpose();
  const Eigen::Matrix<double, Eigen::Dynamic, static_cast<int>(VDimension)> centred =
    points.rowwise() - centroid.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, static_cast<int>(VDimension)>> svd(centred,
                                                                                                  Eigen::ComputeFullV);
  const auto & singular = svd.singularValues();
  if (singular(VDimension - 1) <= 1e-9 * singular(0))
  {
    const VectorType<VDimension> normal = svd.matrixV().col(VDimension - 1);
    std::ostringstream message;
    message << role << ": all " << count << " points (1 to " << count << ") lie on one "
            << (VDimension == 2 ? "line" : "plane") << " through (" << centroid.transpose() << ") with normal ("
            << normal.transpose() << "); the affine part of the RBF system needs points that span " << VDimension
            << " dimensions";
    throw InputError(message.str());
  }
}

template <unsigned int VDimension>
void
ValidateConstraintPairs(const PointMatrix<VDimension> & source, const PointMatrix<VDimension> & target)
{
  if (source.rows() != target.rows())
  {
    std::ostringstream message;
    message << "landmark count mismatch: " << source.rows() << " source points but " << target.rows()
            << " target points";
    throw InputError(message.str());
  }
  ValidateConstraintPoints<VDimension>(source, "source landmarks");
  ValidateConstraintPoints<VDimension>(target, "target landmarks");
}

} // namespace foldfree
