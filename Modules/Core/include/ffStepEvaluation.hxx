#pragma once

#include "ffStepEvaluation.h"
#include "ffStepLength.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

namespace foldfree
{

template <unsigned int VDimension>
StepEvaluation<VDimension>
EvaluateStep(const RBFInterpolant<VDimension> & interpolant, const PointMatrix<VDimension> & samples)
{
  using VectorT = VectorType<VDimension>;
  using MatrixT = SquareMatrixType<VDimension>;
  StepEvaluation<VDimension> evaluation;
  const Eigen::Index count = samples.rows();
  evaluation.Displacement.resize(count, VDimension);
  evaluation.DeterminantCoefficients.resize(count, VDimension);
  evaluation.StepLengthBound = tbb::parallel_reduce(
    tbb::blocked_range<Eigen::Index>(0, count, 1024),
    std::numeric_limits<double>::infinity(),
    [&](const tbb::blocked_range<Eigen::Index> & range, double bound)
    {
      VectorT u;
      MatrixT gradient;
      VectorT cusp;
      for (Eigen::Index k = range.begin(); k != range.end(); ++k)
      {
        const VectorT x = samples.row(k).transpose();
        interpolant.EvaluateWithGradient(x, u, gradient, cusp);
        evaluation.Displacement.row(k) = u.transpose();
        evaluation.DeterminantCoefficients.row(k) = DeterminantPolynomial<VDimension>(gradient).transpose();
        bound = std::min(bound, PointStepLength<VDimension>(gradient, cusp));
      }
      return bound;
    },
    [](double a, double b) { return std::min(a, b); });
  return evaluation;
}

template <unsigned int VDimension>
double
StepLengthBound(const RBFInterpolant<VDimension> & interpolant, const PointMatrix<VDimension> & points)
{
  using VectorT = VectorType<VDimension>;
  using MatrixT = SquareMatrixType<VDimension>;
  return tbb::parallel_reduce(
    tbb::blocked_range<Eigen::Index>(0, points.rows(), 1024),
    std::numeric_limits<double>::infinity(),
    [&](const tbb::blocked_range<Eigen::Index> & range, double bound)
    {
      VectorT u;
      MatrixT gradient;
      VectorT cusp;
      for (Eigen::Index k = range.begin(); k != range.end(); ++k)
      {
        interpolant.EvaluateWithGradient(points.row(k).transpose(), u, gradient, cusp);
        bound = std::min(bound, PointStepLength<VDimension>(gradient, cusp));
      }
      return bound;
    },
    [](double a, double b) { return std::min(a, b); });
}

} // namespace foldfree
