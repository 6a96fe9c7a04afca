#pragma once

#include "ffRBFInterpolant.h"
#include "ffInputError.h"

#include <Eigen/LU>

#include <algorithm>

#include <cmath>
#include <sstream>

namespace foldfree
{
namespace detail
{
// Below this distance a sample counts as sitting on a biharmonic centre, where the direction (x - c)/r is
// undefined and the cusp bound is used instead.
constexpr double CuspRadius = 1e-9;

// The hot loop: sum over centres j of lambda_j phi(r_j) and lambda_j (x - c_j)^T phi'(r_j)/r_j (Eq. 4.6, 4.7).
// Fixed-size accumulators and an OpenMP SIMD reduction let the compiler vectorise over centres.
template <unsigned int VDimension, typename TProfile>
inline void
AccumulateRadialTerms(const std::array<std::vector<double>, VDimension> & centres,
                      const std::array<std::vector<double>, VDimension> & weights,
                      double parameter,
                      const double * x,
                      double * u,
                      double * gradient,
                      double * cuspBound)
{
  constexpr unsigned int D = VDimension;
  const int count = static_cast<int>(centres[0].size());
  std::array<const double *, D> c{};
  std::array<const double *, D> w{};
  for (unsigned int k = 0; k < D; ++k)
  {
    c[k] = centres[k].data();
    w[k] = weights[k].data();
  }
  double uSum[D] = {};
  double gSum[D * D] = {};
  double cuspSum[D] = {};
  constexpr double cuspRadius2 = CuspRadius * CuspRadius;
#pragma omp simd reduction(+ : uSum[:D], gSum[:D * D], cuspSum[:D])
  for (int j = 0; j < count; ++j)
  {
    double d[D];
    double r2 = 0.0;
    for (unsigned int k = 0; k < D; ++k)
    {
      d[k] = x[k] - c[k][j];
      r2 += d[k] * d[k];
    }
    double phi = 0.0;
    double factor = 0.0;
    TProfile::Evaluate(r2, parameter, phi, factor);
    if constexpr (TProfile::HasCusp)
    {
      const bool atCentre = r2 < cuspRadius2;
      factor = atCentre ? 0.0 : factor;
      for (unsigned int i = 0; i < D; ++i)
      {
        cuspSum[i] += atCentre ? std::abs(w[i][j]) : 0.0;
      }
    }
    for (unsigned int i = 0; i < D; ++i)
    {
      const double wi = w[i][j];
      uSum[i] += wi * phi;
      const double wf = wi * factor;
      for (unsigned int k = 0; k < D; ++k)
      {
        gSum[i * D + k] += wf * d[k];
      }
    }
  }
  for (unsigned int i = 0; i < D; ++i)
  {
    u[i] = uSum[i];
    cuspBound[i] = cuspSum[i];
    for (unsigned int k = 0; k < D; ++k)
    {
      gradient[i * D + k] = gSum[i * D + k];
    }
  }
}
} // namespace detail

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

  m_Kernel = kernel;
  m_Centres = centres;
  m_Weights = solution.topRows(m);
  const MatrixType scaledAffine = solution.middleRows(m, n).transpose();
  m_AffineMatrix = scaledAffine / scale;
  m_Translation = solution.row(m + n).transpose() - m_AffineMatrix * centroid;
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
void
RBFInterpolant<VDimension>::EvaluateWithGradient(const VectorType & x,
                                                 VectorType & u,
                                                 MatrixType & gradient,
                                                 VectorType & cuspBound) const
{
  // Row-major scratch so the loop writes G(i, k) at i * D + k whatever Eigen's storage order.
  std::array<double, VDimension * VDimension> g{};
  const double parameter = m_Kernel.ProfileParameter();
  DispatchKernelProfile(
    m_Kernel,
    [&](auto profile)
    {
      detail::AccumulateRadialTerms<VDimension, decltype(profile)>(
        m_CentreComponents, m_WeightComponents, parameter, x.data(), u.data(), g.data(), cuspBound.data());
    });
  for (unsigned int i = 0; i < VDimension; ++i)
  {
    for (unsigned int k = 0; k < VDimension; ++k)
    {
      gradient(i, k) = g[i * VDimension + k];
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
