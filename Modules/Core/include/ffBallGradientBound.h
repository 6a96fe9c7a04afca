#pragma once

#include "ffRBFInterpolant.h"

namespace foldfree
{

/** \class BallGradientBound
 * \brief What one RBF step's gradient can do on a whole ball B(y, rho), not only at its centre y: the quantities the
 * cell certificate takes its step length from (Documentation/Algorithm.md, "Certified cells").
 *
 * Every term lambda_j phi(|x - c_j|) whose centre is far from the ball (|y - c_j| >= 2 rho) enters Gradient at y,
 * and its gradient's variation over the ball is bounded by rho times the kernel's Hessian norm bound on
 * [|y - c_j| - rho, |y - c_j| + rho] (mean value theorem), or by the sum of the two gradient sizes when that is
 * smaller. A term whose centre is near (|y - c_j| < 2 rho, the biharmonic cusp included) is left out of Gradient
 * altogether and bounded by its largest slope on the ball. Hence for every x in the ball and every generalised
 * gradient G(x) (one-sided at a cusp): ||G_i(x) - Gradient_i|| <= RowVariation(i), and
 * ||G(x) - Gradient||_2 <= Variation.
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
struct BallGradientBound
{
  /** Delta u(y), all terms (Eq. 4.6). */
  VectorType<VDimension> Displacement{ VectorType<VDimension>::Zero() };
  /** G(y) of the far terms and the affine part (Eq. 4.7). */
  SquareMatrixType<VDimension> Gradient{ SquareMatrixType<VDimension>::Zero() };
  /** Row bounds e_i: ||G_i(x) - Gradient_i|| <= e_i for every x in the ball. */
  VectorType<VDimension> RowVariation{ VectorType<VDimension>::Zero() };
  /** ||Gradient||_2 (exact, from the eigenvalues of Gradient^T Gradient). */
  double GradientNorm{ 0.0 };
  /** lambda_min of the symmetric part of Gradient: sigma_min(I + delta Gradient) >= 1 + delta SymmetricMinimum for
   * every delta >= 0 where that is positive (a rotation costs nothing, unlike 1 - delta ||Gradient||). */
  double SymmetricMinimum{ 0.0 };
  /** ||e||: bounds ||G(x) - Gradient||_2 (spectral norm below Frobenius norm). */
  double Variation{ 0.0 };
  /** True if a biharmonic centre lies inside the ball: its term has a cone point there. */
  bool ContainsCusp{ false };

  /** Bounds ||G(x)||_2 for every x in the ball. */
  double
  GradientNormBound() const
  {
    return GradientNorm + Variation;
  }
};

/** Bounds the gradient of `interpolant` on the ball B(y, rho) (rho >= 0; rho = 0 evaluates at y, a cusp at y
 * then counting as near).
 * @param[in] interpolant  one step's RBF (Eq. 4.5)
 * @param[in] y            centre of the ball
 * @param[in] rho          its radius
 */
template <unsigned int VDimension>
BallGradientBound<VDimension>
BoundGradientOnBall(const RBFInterpolant<VDimension> & interpolant, const VectorType<VDimension> & y, double rho);

extern template BallGradientBound<2>
BoundGradientOnBall<2>(const RBFInterpolant<2> &, const VectorType<2> &, double);
extern template BallGradientBound<3>
BoundGradientOnBall<3>(const RBFInterpolant<3> &, const VectorType<3> &, double);

} // namespace foldfree

#include "ffBallGradientBound.hxx"
