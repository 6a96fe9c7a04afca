#pragma once

#include "ffOneShotDeformation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace foldfree
{

template <unsigned int VDimension>
Eigen::VectorXd
OneShotJacobianDeterminants(const PointMatrix<VDimension> & source,
                            const PointMatrix<VDimension> & target,
                            const RadialKernel & kernel,
                            const PointMatrix<VDimension> & points)
{
  using MatrixT = SquareMatrixType<VDimension>;
  RBFInterpolant<VDimension> interpolant;
  interpolant.Fit(source, target - source, kernel);
  Eigen::VectorXd determinants(points.rows());
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.rows(), 1024),
                    [&](const tbb::blocked_range<Eigen::Index> & range)
                    {
                      VectorType<VDimension> u;
                      MatrixT gradient;
                      for (Eigen::Index k = range.begin(); k != range.end(); ++k)
                      {
                        interpolant.EvaluateWithGradient(points.row(k).transpose(), u, gradient);
                        determinants(k) = (MatrixT::Identity() + gradient).determinant();
                      }
                    });
  return determinants;
}

} // namespace foldfree
