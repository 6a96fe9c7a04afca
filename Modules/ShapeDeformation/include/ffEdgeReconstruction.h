#pragma once

#include "ffTriangleMeshTopology.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace foldfree
{

/** One 2 x 2 matrix per triangle: the local step's Jacobians (rest -> deformed). */
using TriangleJacobians = std::vector<Eigen::Matrix2d>;

/** \class EdgeReconstruction
 * \brief The global step of Eq. 5.10: the vertices Y minimizing sum_T sum_{edges ij of T} |Y_j - Y_i - A_T (X_j -
 * X_i)|^2 for given per-triangle Jacobians A_T of the rest mesh X. The normal equations are a graph Laplacian (each
 * triangle edge counted once per triangle), factorized once by CHOLMOD.
 *
 * Without fixed vertices (the thesis' choice, which keeps the field consistent) the solution is defined up to a
 * translation; Solve returns the one whose `anchors` have the mean `anchorMean`. With fixed vertices (the ARAP
 * baselines' hard positional constraints) those are held at the given positions.
 * \ingroup FoldFreeShapeDeformation */
class EdgeReconstruction
{
public:
  /** `fixed`: vertex indices held in Solve (may be empty). `rest` and `triangles` are kept by reference and must
   * outlive the object. Throws InputError for an index out of range. */
  EdgeReconstruction(const PointMatrix<2> & rest, const TriangleMatrix & triangles, const std::vector<int> & fixed);
  ~EdgeReconstruction();
  EdgeReconstruction(const EdgeReconstruction &) = delete;
  EdgeReconstruction &
  operator=(const EdgeReconstruction &) = delete;

  /** Without fixed vertices: the minimizer, translated so that the mean of rows `anchors` is `anchorMean` (all
   * vertices when `anchors` is empty). */
  PointMatrix<2>
  Solve(const TriangleJacobians & jacobians,
        const std::vector<int> & anchors,
        const Eigen::RowVector2d & anchorMean) const;

  /** With fixed vertices: the minimizer with the fixed vertices at `fixedPositions` (#fixed by 2, in the order given
   * to the constructor). */
  PointMatrix<2>
  SolveWithFixed(const TriangleJacobians & jacobians, const PointMatrix<2> & fixedPositions) const;

private:
  Eigen::Matrix<double, Eigen::Dynamic, 2>
  RightHandSide(const TriangleJacobians & jacobians) const;

  struct Factorization;
  const PointMatrix<2> & m_Rest;
  const TriangleMatrix & m_Triangles;
  std::vector<int> m_Fixed;
  std::vector<int> m_Unknown; // vertex -> row of the reduced system, -1 when fixed (or the pinned vertex)
  std::unique_ptr<Factorization> m_Factorization;
};

/** The Jacobian A of each triangle of `deformed` against `rest`: A [x1 - x0, x2 - x0] = [y1 - y0, y2 - y0]. */
TriangleJacobians
ComputeTriangleJacobians(const PointMatrix<2> & rest,
                         const PointMatrix<2> & deformed,
                         const TriangleMatrix & triangles);

} // namespace foldfree
