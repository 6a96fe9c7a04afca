#pragma once

#include "ffRBFInterpolant.h"
#include "ffInputError.h"

#include <Eigen/LU>

#include <algorithm>

#include <cmath>
#include <sstream>

namespace foldfree
{

template <unsigned int VDimension>
void
RBFInterpolant<VDimension>::Fit(const PointMatrixType & centres,
                                const PointMatrixType & displacements,
                                const RadialKernel & kernel)
{
  kernel.Validate();
  if (centres.rows() != displacements.rows())
  {
    std::ostringstream message;
    message << "RBF fit: " << centres.rows() << " centres but " << displacements.rows() << " displacements";
    throw InputError(message.str());
  }
  const Eigen::Index m = centres.rows();
  constexpr Eigen::Index n = VDimension;
  const Eigen::Index size = m + n + 1;

  // The polynomial block uses centred, scaled coordinates (same affine space, far better conditioned K when
  // coordinates are in millimetres); A and b are mapped back afterwards.
  const VectorType centroid = centres.colwise().mean().transpose();
  const double scale = std::max((centres.rowwise() - centroid.transpose()).cwiseAbs().maxCoeff(), 1e-300);

  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(size, size);
  for (Eigen::Index k = 0; k < m; ++k)
  {
    for (Eigen::Index l = 0; l <= k; ++l)
    {
      const double value = kernel.Value((centres.row(k) - centres.row(l)).norm());
      K(k, l) = value;
      K(l, k) = value;
    }
    for (Eigen::Index d = 0; d < n; ++d)
    {
      const double p = (centres(k, d) - centroid(d)) / scale;
      K(k, m + d) = p;
      K(m + d, k) = p;
    }
    K(k, m + n) = 1.0;
    K(m + n, k) = 1.0;
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, n);
  rhs.topRows(m) = displacements;

  // Eq. 4.5: one factorization, VDimension right-hand sides.
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
  const double reciprocalCondition = lu.rcond();
  if (!(reciprocalCondition > 1e-14))
  {
    std::ostringstream message;
    message << "RBF system (Eq. 4.5) with kernel " << kernel.Describe() << " on " << m
            << " constraint points is numerically singular (reciprocal condition " << reciprocalCondition << ")";
    if (kernel.Type == KernelType::Gaussian)
    {
      message << "; choose a sigma closer to the landmark spacing";
    }
    throw InputError(message.str());
  }
  const Eigen::MatrixXd solution = lu.solve(rhs);

  const MatrixType scaledAffine = solution.middleRows(m, n).transpose();
  const MatrixType affine = scaledAffine / scale;
  SetCoefficients(kernel, centres, solution.topRows(m), affine, solution.row(m + n).transpose() - affine * centroid);
}

template <unsigned int VDimension>
void
RBFInterpolant<VDimension>::SetCoefficients(const RadialKernel & kernel,
                                            const PointMatrixType & centres,
                                            const PointMatrixType & weights,
                                            const MatrixType & affineMatrix,
                                            const VectorType & translation)
{
  if (weights.rows() != centres.rows())
  {
    throw InputError("RBF interpolant: " + std::to_string(weights.rows()) + " weight vectors for " +
                     std::to_string(centres.rows()) + " centres");
  }
  kernel.Validate();
  m_Kernel = kernel;
  m_Centres = centres;
  m_Weights = weights;
  m_AffineMatrix = affineMatrix;
  m_Translation = translation;
  const Eigen::Index m = centres.rows();
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    m_CentreComponents[d].assign(m, 0.0);
    m_WeightComponents[d].assign(m, 0.0);
    for (Eigen::Index k = 0; k < m; ++k)
    {
      m_CentreComponents[d][k] = centres(k, d);
      m_WeightComponents[d][k] = m_Weights(k, d);
    }
  }
}

template <unsigned int VDimension>
auto
RBFInterpolant<VDimension>::Evaluate(const VectorType & x) const -> VectorType
{
  VectorType u;
  MatrixType gradient;
  EvaluateWithGradient(x, u, gradient);
  return u;
}

template <unsigned int VDimension>
detail::RadialTermsInput
RBFInterpolant<VDimension>::KernelInput() const
{
  detail::RadialTermsInput input;
  input.Kernel = m_Kernel.Type;
  input.ProfileParameter = m_Kernel.ProfileParameter();
  input.NumberOfCentres = static_cast<int>(m_Centres.rows());
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    input.Centre[d] = m_CentreComponents[d].data();
    input.Weight[d] = m_WeightComponents[d].data();
  }
  return input;
}

template <unsigned int VDimension>
void
RBFInterpolant<VDimension>::EvaluateBlock(const double (&x)[VDimension][BlockWidth],
                                          int count,
                                          VectorType * u,
                                          MatrixType * gradient,
                                          VectorType * cuspBound) const
{
  constexpr int W = BlockWidth;
  constexpr int D = static_cast<int>(VDimension);
  // Unused lanes repeat sample 0, so every lane computes something finite.
  double padded[VDimension][W];
  for (int d = 0; d < D; ++d)
  {
    for (int s = 0; s < W; ++s)
    {
      padded[d][s] = x[d][s < count ? s : 0];
    }
  }
  const detail::RadialTermsInput input = KernelInput();
  double uBlock[D * W];
  double gBlock[D * D * W];
  double cuspBlock[D * W];
  if constexpr (VDimension == 2)
  {
    detail::AccumulateRadialTermsBlock2D(input, padded, uBlock, gBlock, cuspBlock);
  }
  else
  {
    static_assert(VDimension == 3, "the radial-term kernels are compiled for 2 and 3 dimensions");
    detail::AccumulateRadialTermsBlock3D(input, padded, uBlock, gBlock, cuspBlock);
  }
  for (int s = 0; s < count; ++s)
  {
    VectorType position;
    for (int d = 0; d < D; ++d)
    {
      position(d) = padded[d][s];
    }
    for (int i = 0; i < D; ++i)
    {
      u[s](i) = uBlock[i * W + s];
      cuspBound[s](i) = cuspBlock[i * W + s];
      for (int k = 0; k < D; ++k)
      {
        gradient[s](i, k) = gBlock[(i * D + k) * W + s];
      }
    }
    u[s] += m_AffineMatrix * position + m_Translation;
    gradient[s] += m_AffineMatrix;
  }
}

template <unsigned int VDimension>
void
RBFInterpolant<VDimension>::EvaluateWithGradient(const VectorType & x,
                                                 VectorType & u,
                                                 MatrixType & gradient,
                                                 VectorType & cuspBound) const
{
  constexpr int D = static_cast<int>(VDimension);
  const detail::RadialTermsInput input = KernelInput();
  double position[VDimension];
  for (int d = 0; d < D; ++d)
  {
    position[d] = x(d);
  }
  double g[D * D];
  if constexpr (VDimension == 2)
  {
    detail::AccumulateRadialTermsPoint2D(input, position, u.data(), g, cuspBound.data());
  }
  else
  {
    detail::AccumulateRadialTermsPoint3D(input, position, u.data(), g, cuspBound.data());
  }
  // g is row-major: G(i, k) at i * D + k whatever Eigen's storage order.
  for (int i = 0; i < D; ++i)
  {
    for (int k = 0; k < D; ++k)
    {
      gradient(i, k) = g[i * D + k];
    }
  }
  u += m_AffineMatrix * x + m_Translation;
  gradient += m_AffineMatrix;
}

template <unsigned int VDimension>
void
RBFInterpolant<VDimension>::EvaluateWithGradient(const VectorType & x, VectorType & u, MatrixType & gradient) const
{
  VectorType cuspBound;
  EvaluateWithGradient(x, u, gradient, cuspBound);
}

} // namespace foldfree
