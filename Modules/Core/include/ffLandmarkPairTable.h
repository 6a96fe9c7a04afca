#pragma once

#include "ffPointMatrix.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace foldfree
{

/** \class LandmarkPairTable
 * \brief Landmark pairs read from a CSV file with a header row.
 *
 * Columns (any order, names case-sensitive): fixed_x, fixed_y[, fixed_z], moving_x, moving_y[, moving_z] and
 * an optional label. Coordinates are physical and used as they are (for images: ITK's LPS). Blank lines and
 * lines starting with '#' are skipped. The fixed points are where a point is (source), the moving points
 * where it must go (target) for a forward map of points; for image resampling the same file reads as ITK's
 * fixed/moving landmark pair.
 * \ingroup FoldFreeCore
 */
struct LandmarkPairTable
{
  unsigned int Dimension{ 3 };
  /** #L by Dimension */
  Eigen::MatrixXd Fixed;
  /** #L by Dimension */
  Eigen::MatrixXd Moving;
  /** #L labels; empty strings when the file has no label column. */
  std::vector<std::string> Labels;

  template <unsigned int VDimension>
  PointMatrix<VDimension>
  FixedPoints() const
  {
    return Fixed;
  }

  template <unsigned int VDimension>
  PointMatrix<VDimension>
  MovingPoints() const
  {
    return Moving;
  }
};

/** Reads a landmark pair CSV. Throws InputError naming the file, and the line and column where one is at
 * fault: unreadable file, missing columns, a value that is not a finite number, a row with the wrong number
 * of fields, no rows. */
LandmarkPairTable
ReadLandmarkPairTable(const std::string & path);

/** Writes `table` in the format ReadLandmarkPairTable reads, with full double precision, through a temporary
 * file renamed into place (no partial file on failure). Throws InputError if the file cannot be written. */
void
WriteLandmarkPairTable(const std::string & path, const LandmarkPairTable & table);

} // namespace foldfree
