#pragma once

#include "ffTriangleMeshTopology.h"

#include <Eigen/Core>

namespace foldfree
{

/** \class HodgeDecomposition
 * \brief A piecewise-constant vector field on a planar triangle mesh (one vector per triangle) split as
 * v = grad f + J grad psi + h (Eq. 5.6-5.8, Tong et al. 2003): f and psi piecewise linear (one value per vertex),
 * J the rotation by +90 degrees, psi = 0 on the boundary, f with mean 0; h is what is left (the harmonic part,
 * zero on a simply connected domain up to discretization).
 * \ingroup FoldFreeShapeDeformation */
struct HodgeDecomposition
{
  /** #V: the potential f (mean 0). */
  Eigen::VectorXd Potential;
  /** #V: the stream function psi (0 on every boundary vertex). */
  Eigen::VectorXd StreamFunction;
  /** #T by 2: grad f per triangle (the integrable part). */
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> Gradient;
  /** #T by 2: J grad psi per triangle (the curl part v_c of Eq. 5.8). */
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> Rotational;
  /** #T by 2: v - Gradient - Rotational. */
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> Harmonic;
};

/** Decomposes `field` (#T by 2, one vector per triangle) on the planar mesh `vertices` (#V by 2) / `triangles`
 * (counter-clockwise): f from the area-weighted Poisson equation sum_k |T_k| grad phi_ik . (grad f - v_k) = 0 with
 * natural boundary conditions (its discrete divergence), psi from Eq. 5.8, sum_k |T_k| grad phi_ik x (J grad psi -
 * v_k) = 0 at interior vertices (its discrete curl), both with the cotangent stiffness matrix factorized by CHOLMOD.
 * Throws InputError for a field of the wrong size, non-finite values or a degenerate triangle. */
HodgeDecomposition
DecomposeVectorField(const PointMatrix<2> & vertices,
                     const TriangleMatrix & triangles,
                     const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> & field);

/** The gradient (#T by 2) of the piecewise-linear function `values` (#V) on each triangle. */
Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>
PiecewiseLinearGradient(const PointMatrix<2> & vertices,
                        const TriangleMatrix & triangles,
                        const Eigen::VectorXd & values);

} // namespace foldfree
