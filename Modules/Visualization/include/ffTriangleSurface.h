#pragma once

#include "ffPointMatrix.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace foldfree
{

/** Rows of integer vertex indices: one triangle (3 columns) or one tetrahedron (4 columns) per row. */
template <int VCorners>
using CellMatrix = Eigen::Matrix<int, Eigen::Dynamic, VCorners, Eigen::RowMajor>;

/** \class NamedArray
 * \brief A named attribute of points or cells, as VTK stores it: one row per point (or cell), one column per
 * component (1: scalar, 3: vector).
 * \ingroup FoldFreeVisualization
 */
struct NamedArray
{
  std::string Name;
  Eigen::MatrixXd Values;
};

/** \class TriangleSurface
 * \brief A triangle surface in physical space (for images: ITK's LPS, mm). Triangles are counter-clockwise seen
 * from outside (outward normals), the convention VTK, libigl and TetGen share.
 * \ingroup FoldFreeVisualization
 */
struct TriangleSurface
{
  /** #V by 3 */
  PointMatrix<3> Vertices;
  /** #T by 3 indices into Vertices */
  CellMatrix<3> Triangles;
  /** Arrays with #V rows, written to .vtp files (other formats hold geometry only). */
  std::vector<NamedArray> PointData;
  /** Arrays with #T rows, written to .vtp files. */
  std::vector<NamedArray> CellData;
};

} // namespace foldfree
