#pragma once

#include "ffCompositeMap.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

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
  VectorType block[BlockWidth];
  for (int s = 0; s < count; ++s)
  {
    block[s] = points.row(first + s).transpose();
  }
  TransformBlock(block, count, images, jacobians);
}

template <unsigned int VDimension>
void
CompositeMap<VDimension>::TransformBlock(const VectorType * points,
                                         int count,
                                         VectorType * images,
                                         MatrixType * jacobians) const
{
  constexpr int W = BlockWidth;
  double x[VDimension][W];
  VectorType u[W];
  MatrixType gradient[W];
  VectorType cusp[W];
  for (int s = 0; s < count; ++s)
  {
    images[s] = points[s];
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

template <unsigned int VDimension>
bool
CompositeMap<VDimension>::InverseTransformPoint(const VectorType & y,
                                                VectorType & x,
                                                double tolerance,
                                                unsigned int maximumIterations) const
{
  bool converged = true;
  VectorType target = y;
  VectorType u;
  MatrixType gradient;
  for (auto step = m_Steps.rbegin(); step != m_Steps.rend(); ++step)
  {
    const double delta = step->StepLength;
    x = target - delta * step->Interpolant.Evaluate(target);
    step->Interpolant.EvaluateWithGradient(x, u, gradient);
    VectorType residual = x + delta * u - target;
    unsigned int iteration = 0;
    while (!(residual.norm() <= tolerance) && iteration++ < maximumIterations)
    {
      const MatrixType stepJacobian = MatrixType::Identity() + delta * gradient;
      VectorType candidate = x - stepJacobian.partialPivLu().solve(residual);
      step->Interpolant.EvaluateWithGradient(candidate, u, gradient);
      VectorType candidateResidual = candidate + delta * u - target;
      if (!(candidateResidual.norm() < residual.norm()))
      {
        // The fixed-point map x <- target - delta Delta u(x) contracts where the step-length bound holds.
        candidate = target - delta * step->Interpolant.Evaluate(x);
        step->Interpolant.EvaluateWithGradient(candidate, u, gradient);
        candidateResidual = candidate + delta * u - target;
      }
      x = candidate;
      residual = candidateResidual;
    }
    converged = converged && residual.norm() <= tolerance;
    target = x;
  }
  x = target;
  return converged;
}

template <unsigned int VDimension>
auto
CompositeMap<VDimension>::InverseTransformPoints(const PointMatrixType & points,
                                                 double tolerance,
                                                 Eigen::Index * failures) const -> PointMatrixType
{
  constexpr int W = RBFInterpolant<VDimension>::BlockWidth;
  constexpr unsigned int newtonIterations = 20;
  PointMatrixType preimages(points.rows(), VDimension);
  std::atomic<Eigen::Index> failed{ 0 };
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 512),
                    [&](const tbb::blocked_range<Eigen::Index> & range)
                    {
                      double x[VDimension][W];
                      VectorType target[W];
                      VectorType current[W];
                      VectorType u[W];
                      MatrixType gradient[W];
                      VectorType cusp[W];
                      const auto evaluate = [&](const VectorType * at, int count)
                      {
                        for (int s = 0; s < count; ++s)
                        {
                          for (unsigned int d = 0; d < VDimension; ++d)
                          {
                            x[d][s] = at[s](d);
                          }
                        }
                        for (int s = count; s < W; ++s)
                        {
                          for (unsigned int d = 0; d < VDimension; ++d)
                          {
                            x[d][s] = at[0](d);
                          }
                        }
                        return count;
                      };
                      for (Eigen::Index first = range.begin(); first < range.end(); first += W)
                      {
                        const int count = static_cast<int>(std::min<Eigen::Index>(W, range.end() - first));
                        for (int s = 0; s < count; ++s)
                        {
                          current[s] = points.row(first + s).transpose();
                        }
                        bool blockConverged = true;
                        // Newton's iteration on the whole block, 8 points per RBF evaluation; a block that does not
                        // settle is redone point by point with the safeguarded InverseTransformPoint.
                        for (auto step = m_Steps.rbegin(); step != m_Steps.rend() && blockConverged; ++step)
                        {
                          const double delta = step->StepLength;
                          for (int s = 0; s < count; ++s)
                          {
                            target[s] = current[s];
                          }
                          step->Interpolant.EvaluateBlock(x, evaluate(target, count), u, gradient, cusp);
                          for (int s = 0; s < count; ++s)
                          {
                            current[s] = target[s] - delta * u[s];
                          }
                          bool settled = false;
                          for (unsigned int iteration = 0; iteration <= newtonIterations && !settled; ++iteration)
                          {
                            step->Interpolant.EvaluateBlock(x, evaluate(current, count), u, gradient, cusp);
                            settled = true;
                            for (int s = 0; s < count; ++s)
                            {
                              const VectorType residual = current[s] + delta * u[s] - target[s];
                              if (!(residual.norm() <= tolerance)) // a NaN residual is not settled
                              {
                                settled = false;
                                const MatrixType stepJacobian = MatrixType::Identity() + delta * gradient[s];
                                current[s] -= stepJacobian.partialPivLu().solve(residual);
                              }
                            }
                          }
                          blockConverged = settled;
                        }
                        for (int s = 0; s < count; ++s)
                        {
                          if (!blockConverged)
                          {
                            VectorType preimage;
                            if (!InverseTransformPoint(points.row(first + s).transpose(), preimage, tolerance))
                            {
                              ++failed;
                            }
                            current[s] = preimage;
                          }
                          preimages.row(first + s) = current[s].transpose();
                        }
                      }
                    });
  if (failures)
  {
    *failures = failed.load();
  }
  return preimages;
}

} // namespace foldfree
