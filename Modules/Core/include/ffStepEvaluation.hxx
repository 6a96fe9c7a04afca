#pragma once

#include "ffStepEvaluation.h"
#include "ffStepLength.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

namespace foldfree
{
namespace detail
{
// Calls function(k, u, G, cusp) for every point k of `range`, evaluating the RBF a block of samples at a time.
template <unsigned int VDimension, typename TFunction>
void
ForEachBlock(const RBFInterpolant<VDimension> & interpolant,
             const PointMatrix<VDimension> & points,
             const tbb::blocked_range<Eigen::Index> & range,
             TFunction && function)
{
  constexpr int W = RBFInterpolant<VDimension>::BlockWidth;
  double x[VDimension][W];
  VectorType<VDimension> u[W];
  SquareMatrixType<VDimension> gradient[W];
  VectorType<VDimension> cusp[W];
  for (Eigen::Index first = range.begin(); first < range.end(); first += W)
  {
    const int count = static_cast<int>(std::min<Eigen::Index>(W, range.end() - first));
    for (int s = 0; s < count; ++s)
    {
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        x[d][s] = points(first + s, d);
      }
    }
    interpolant.EvaluateBlock(x, count, u, gradient, cusp);
    for (int s = 0; s < count; ++s)
    {
      function(first + s, u[s], gradient[s], cusp[s]);
    }
  }
}
} // namespace detail

template <unsigned int VDimension>
void
EvaluateStep(const RBFInterpolant<VDimension> & interpolant,
             const PointMatrix<VDimension> & samples,
             StepEvaluation<VDimension> & evaluation)
{
  using VectorT = VectorType<VDimension>;
  using MatrixT = SquareMatrixType<VDimension>;
  const Eigen::Index count = samples.rows();
  evaluation.Displacement.resize(count, VDimension);
  evaluation.DeterminantCoefficients.resize(count, VDimension);
  // The largest gradient row norm is reduced rather than the pointwise step lengths: the same minimum, one
  // square root and no division per sample.
  const double largestNorm = tbb::parallel_reduce(
    tbb::blocked_range<Eigen::Index>(0, count, 1024),
    0.0,
    [&](const tbb::blocked_range<Eigen::Index> & range, double largest)
    {
      detail::ForEachBlock<VDimension>(
        interpolant,
        samples,
        range,
        [&](Eigen::Index k, const VectorT & u, const MatrixT & gradient, const VectorT & cusp)
        {
          evaluation.Displacement.row(k) = u.transpose();
          evaluation.DeterminantCoefficients.row(k) = DeterminantPolynomial<VDimension>(gradient).transpose();
          largest = std::max(largest, MaximumGradientRowNorm<VDimension>(gradient, cusp));
        });
      return largest;
    },
    [](double a, double b) { return std::max(a, b); });
  evaluation.StepLengthBound = StepLengthFromRowNorm<VDimension>(largestNorm);
}

template <unsigned int VDimension>
StepEvaluation<VDimension>
EvaluateStep(const RBFInterpolant<VDimension> & interpolant, const PointMatrix<VDimension> & samples)
{
  StepEvaluation<VDimension> evaluation;
  EvaluateStep<VDimension>(interpolant, samples, evaluation);
  return evaluation;
}

template <unsigned int VDimension>
double
StepLengthBound(const RBFInterpolant<VDimension> & interpolant, const PointMatrix<VDimension> & points)
{
  using VectorT = VectorType<VDimension>;
  using MatrixT = SquareMatrixType<VDimension>;
  const double largestNorm = tbb::parallel_reduce(
    tbb::blocked_range<Eigen::Index>(0, points.rows(), 1024),
    0.0,
    [&](const tbb::blocked_range<Eigen::Index> & range, double largest)
    {
      detail::ForEachBlock<VDimension>(
        interpolant,
        points,
        range,
        [&](Eigen::Index, const VectorT &, const MatrixT & gradient, const VectorT & cusp)
        { largest = std::max(largest, MaximumGradientRowNorm<VDimension>(gradient, cusp)); });
      return largest;
    },
    [](double a, double b) { return std::max(a, b); });
  return StepLengthFromRowNorm<VDimension>(largestNorm);
}

} // namespace foldfree
