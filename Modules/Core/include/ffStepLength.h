#pragma once

#include "ffPointMatrix.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace foldfree
{

/** max_i (||G_i(x)|| + cuspBound(i)): the gradient size the step length of Eq. 4.15 depends on. cuspBound(i)
 * is added to ||G_i|| (triangle inequality) where a biharmonic centre's one-sided gradient is direction
 * dependent; see RBFInterpolant::EvaluateWithGradient. */
template <unsigned int VDimension>
inline double
MaximumGradientRowNorm(const SquareMatrixType<VDimension> & gradient, const VectorType<VDimension> & cuspBound)
{
  if (cuspBound.isZero())
  {
    return std::sqrt(gradient.rowwise().squaredNorm().maxCoeff());
  }
  double largest = 0.0;
  for (unsigned int i = 0; i < VDimension; ++i)
  {
    largest = std::max(largest, gradient.row(i).norm() + cuspBound(i));
  }
  return largest;
}

/** The rigorous step length of Eq. 4.15 (DESIGN.md form) from MaximumGradientRowNorm:
 * delta = 1 / (sqrt(n) max_i ||G_i||). For delta below it, Cauchy-Schwarz gives
 * sum_j |delta G_ij| <= sqrt(n) delta ||G_i|| < 1, so I + delta G is strictly diagonally dominant with positive
 * diagonal and det(I + delta G) > 0 by Gerschgorin (Eq. 4.4). Taking it from the largest row norm over many
 * points gives the minimum of the pointwise step lengths.
 * @return +infinity where the gradient vanishes.
 */
template <unsigned int VDimension>
inline double
StepLengthFromRowNorm(double maximumRowNorm)
{
  if (maximumRowNorm == 0.0)
  {
    return std::numeric_limits<double>::infinity();
  }
  return 1.0 / (std::sqrt(static_cast<double>(VDimension)) * maximumRowNorm);
}

/** delta(x) of Eq. 4.15 at one point. */
template <unsigned int VDimension>
inline double
PointStepLength(const SquareMatrixType<VDimension> & gradient, const VectorType<VDimension> & cuspBound)
{
  return StepLengthFromRowNorm<VDimension>(MaximumGradientRowNorm<VDimension>(gradient, cuspBound));
}

/** Coefficients e_1..e_n of det(I + delta G) = 1 + sum_k e_k delta^k: the elementary symmetric functions of
 * G's eigenvalues (trace, sum of principal 2x2 minors, determinant). Keeping n numbers per sample instead of
 * G's n^2 lets one pass evaluate G before delta is known.
 */
template <unsigned int VDimension>
inline VectorType<VDimension>
DeterminantPolynomial(const SquareMatrixType<VDimension> & G)
{
  VectorType<VDimension> e;
  if constexpr (VDimension == 2)
  {
    e(0) = G(0, 0) + G(1, 1);
    e(1) = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0);
  }
  else
  {
    static_assert(VDimension == 3, "DeterminantPolynomial is written for 2 and 3 dimensions");
    e(0) = G.trace();
    e(1) = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0) + G(0, 0) * G(2, 2) - G(0, 2) * G(2, 0) + G(1, 1) * G(2, 2) -
           G(1, 2) * G(2, 1);
    e(2) = G.determinant();
  }
  return e;
}

/** det(I + delta G) from DeterminantPolynomial's coefficients (Horner). */
template <typename TCoefficients>
inline double
EvaluateDeterminantPolynomial(const TCoefficients & e, double delta)
{
  double value = 0.0;
  for (Eigen::Index k = e.size() - 1; k >= 0; --k)
  {
    value = (value + e(k)) * delta;
  }
  return 1.0 + value;
}

} // namespace foldfree
