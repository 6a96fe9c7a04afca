#pragma once

#include "ffCompositeMap.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace foldfree
{

template <unsigned int VDimension>
auto
CompositeMap<VDimension>::TransformPoint(const VectorType & x) const -> VectorType
{
  VectorType y = x;
  for (const Step & step : m_Steps)
  {
    y += step.StepLength * step.Interpolant.Evaluate(y);
  }
  return y;
}

template <unsigned int VDimension>
auto
CompositeMap<VDimension>::TransformPoint(const VectorType & x, MatrixType & jacobian) const -> VectorType
{
  VectorType y = x;
  jacobian.setIdentity();
  VectorType u;
  MatrixType gradient;
  for (const Step & step : m_Steps)
  {
    step.Interpolant.EvaluateWithGradient(y, u, gradient);
    jacobian = (MatrixType::Identity() + step.StepLength * gradient) * jacobian;
    y += step.StepLength * u;
  }
  return y;
}

template <unsigned int VDimension>
void
CompositeMap<VDimension>::TransformBlock(const PointMatrixType & points,
                                         Eigen::Index first,
                                         int count,
                                         VectorType * images,
                                         MatrixType * jacobians) const
{
  constexpr int W = RBFInterpolant<VDimension>::BlockWidth;
  double x[VDimension][W];
  VectorType u[W];
  MatrixType gradient[W];
  VectorType cusp[W];
  for (int s = 0; s < count; ++s)
  {
    images[s] = points.row(first + s).transpose();
    if (jacobians)
    {
      jacobians[s].setIdentity();
    }
  }
  for (const Step & step : m_Steps)
  {
    for (int s = 0; s < count; ++s)
    {
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        x[d][s] = images[s](d);
      }
    }
    step.Interpolant.EvaluateBlock(x, count, u, gradient, cusp);
    for (int s = 0; s < count; ++s)
    {
      if (jacobians)
      {
        jacobians[s] = (MatrixType::Identity() + step.StepLength * gradient[s]) * jacobians[s];
      }
      images[s] += step.StepLength * u[s];
    }
  }
}

template <unsigned int VDimension>
auto
CompositeMap<VDimension>::TransformPoints(const PointMatrixType & points) const -> PointMatrixType
{
  constexpr int W = RBFInterpolant<VDimension>::BlockWidth;
  PointMatrixType images(points.rows(), VDimension);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 512),
                    [&](const tbb::blocked_range<Eigen::Index> & range)
                    {
                      VectorType block[W];
                      for (Eigen::Index first = range.begin(); first < range.end(); first += W)
                      {
                        const int count = static_cast<int>(std::min<Eigen::Index>(W, range.end() - first));
                        TransformBlock(points, first, count, block, nullptr);
                        for (int s = 0; s < count; ++s)
                        {
                          images.row(first + s) = block[s].transpose();
                        }
                      }
                    });
  return images;
}

template <unsigned int VDimension>
Eigen::VectorXd
CompositeMap<VDimension>::JacobianDeterminants(const PointMatrixType & points) const
{
  constexpr int W = RBFInterpolant<VDimension>::BlockWidth;
  Eigen::VectorXd determinants(points.rows());
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 512),
                    [&](const tbb::blocked_range<Eigen::Index> & range)
                    {
                      VectorType images[W];
                      MatrixType jacobians[W];
                      for (Eigen::Index first = range.begin(); first < range.end(); first += W)
                      {
                        const int count = static_cast<int>(std::min<Eigen::Index>(W, range.end() - first));
                        TransformBlock(points, first, count, images, jacobians);
                        for (int s = 0; s < count; ++s)
                        {
                          determinants(first + s) = jacobians[s].determinant();
                        }
                      }
                    });
  return determinants;
}

} // namespace foldfree
