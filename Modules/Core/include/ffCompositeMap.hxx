#pragma once

#include "ffCompositeMap.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
auto
CompositeMap<VDimension>::TransformPoints(const PointMatrixType & points) const -> PointMatrixType
{
  PointMatrixType images(points.rows(), VDimension);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 512),
                    [&](const tbb::blocked_range<Eigen::Index> & range)
                    {
                      for (Eigen::Index k = range.begin(); k != range.end(); ++k)
                      {
                        images.row(k) = TransformPoint(points.row(k).transpose()).transpose();
                      }
                    });
  return images;
}

template <unsigned int VDimension>
Eigen::VectorXd
CompositeMap<VDimension>::JacobianDeterminants(const PointMatrixType & points) const
{
  Eigen::VectorXd determinants(points.rows());
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 512),
                    [&](const tbb::blocked_range<Eigen::Index> & range)
                    {
                      MatrixType jacobian;
                      for (Eigen::Index k = range.begin(); k != range.end(); ++k)
                      {
                        TransformPoint(points.row(k).transpose(), jacobian);
                        determinants(k) = jacobian.determinant();
                      }
                    });
  return determinants;
}

} // namespace foldfree
