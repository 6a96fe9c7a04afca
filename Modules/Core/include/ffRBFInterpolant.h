#pragma once

#include "ffPointMatrix.h"
#include "ffRadialKernel.h"
#include "ffRadialTermsKernel.h"

#include <array>
#include <vector>

namespace foldfree
{

/** \class RBFInterpolant
 * \brief The RBF displacement with affine part of Eq. 4.2, fitted to constraint displacements by Eq. 4.5 and
 * evaluated with its analytic gradient (Eq. 4.6, 4.7).
 *
 * Delta u(x) = sum_j lambda_j phi(|x - c_j|) + A x + b. The system K [Lambda; A^T; b^T] = [Delta C; 0] with
 * K = [[Phi, P], [P^T, 0]], P = [C, 1], is factorized once and solved for all VDimension right-hand sides.
 * Centres and weights are also kept as one contiguous array per coordinate so that the loop over centres in
 * EvaluateWithGradient vectorises.
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
class RBFInterpolant
{
public:
  static constexpr unsigned int Dimension = VDimension;
  static constexpr int BlockWidth = detail::RadialTermsBlockWidth;
  using PointMatrixType = PointMatrix<VDimension>;
  using VectorType = foldfree::VectorType<VDimension>;
  using MatrixType = SquareMatrixType<VDimension>;

  RBFInterpolant() = default;

  /** Fits the interpolant (Eq. 4.5). Throws InputError when K is numerically singular (e.g. a Gaussian whose
   * sigma is large against the point spacing); the points themselves are expected to be validated already
   * (ValidateConstraintPoints).
   * @param[in] centres        #C by VDimension constraint points C
   * @param[in] displacements  #C by VDimension displacements Delta C the interpolant reproduces at C
   * @param[in] kernel         radial basis function phi
   */
  void
  Fit(const PointMatrixType & centres, const PointMatrixType & displacements, const RadialKernel & kernel);

  /** Sets the coefficients directly (a stored map being read back): Delta u(x) = sum_j weights_j
   * phi(|x - centres_j|) + affineMatrix x + translation. Throws InputError on a row-count mismatch or an
   * invalid kernel. */
  void
  SetCoefficients(const RadialKernel & kernel,
                  const PointMatrixType & centres,
                  const PointMatrixType & weights,
                  const MatrixType & affineMatrix,
                  const VectorType & translation);

  /** Delta u(x) (Eq. 4.6). */
  VectorType
  Evaluate(const VectorType & x) const;

  /** Delta u(x) and G(x) = d Delta u / d x, G(i, j) = d u_i / d x_j (Eq. 4.7 without the identity).
   * At a centre of the biharmonic kernel, where phi(|x - c|) has a cusp, that centre's term contributes 0 to
   * G and |lambda_j(i)| * phi'(0+) to cuspBound(i): for every direction the one-sided gradient's row i lies
   * within cuspBound(i) of G's row i. cuspBound is 0 elsewhere and for smooth kernels.
   */
  void
  EvaluateWithGradient(const VectorType & x, VectorType & u, MatrixType & gradient, VectorType & cuspBound) const;

  /** Block form of EvaluateWithGradient for `count` <= BlockWidth samples, coordinate d of sample s in
   * x[d][s]; writes u[s], gradient[s] and cuspBound[s] for s < count. The loop over centres vectorises over
   * the samples of the block, which is how the multi-threaded passes evaluate. */
  void
  EvaluateBlock(const double (&x)[VDimension][BlockWidth],
                int count,
                VectorType * u,
                MatrixType * gradient,
                VectorType * cuspBound) const;

  /** As above, without the cusp bound. */
  void
  EvaluateWithGradient(const VectorType & x, VectorType & u, MatrixType & gradient) const;

  const PointMatrixType &
  GetCentres() const
  {
    return m_Centres;
  }

  /** #C by VDimension: row j is lambda_j, the weight vector of centre j. */
  const PointMatrixType &
  GetWeights() const
  {
    return m_Weights;
  }

  /** The linear part A of the affine term, (A)_ik = a_ik. */
  const MatrixType &
  GetAffineMatrix() const
  {
    return m_AffineMatrix;
  }

  /** The constant part b of the affine term. */
  const VectorType &
  GetTranslation() const
  {
    return m_Translation;
  }

  const RadialKernel &
  GetKernel() const
  {
    return m_Kernel;
  }

  Eigen::Index
  GetNumberOfCentres() const
  {
    return m_Centres.rows();
  }

private:
  detail::RadialTermsInput
  KernelInput() const;

  RadialKernel m_Kernel{};
  PointMatrixType m_Centres{};
  PointMatrixType m_Weights{};
  MatrixType m_AffineMatrix{ MatrixType::Zero() };
  VectorType m_Translation{ VectorType::Zero() };
  // Structure-of-arrays copies for the vectorised loop over centres.
  std::array<std::vector<double>, VDimension> m_CentreComponents{};
  std::array<std::vector<double>, VDimension> m_WeightComponents{};
};

extern template class RBFInterpolant<2>;
extern template class RBFInterpolant<3>;

} // namespace foldfree

#include "ffRBFInterpolant.hxx"
