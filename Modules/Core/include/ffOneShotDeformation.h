#pragma once

#include "ffRBFInterpolant.h"

#include <Eigen/Core>

namespace foldfree
{

/** Jacobian determinants of the one-shot RBF map x -> x + Delta u(x): a single solve of Eq. 4.5 for the whole
 * displacement, no iteration, as ITK's kernel transforms and plastimatch do. The baseline the iteration is
 * compared with: it is exact at the landmarks but folds where det < 0.
 * @param[in] source  #C by VDimension landmarks
 * @param[in] target  #C by VDimension their targets
 * @param[in] kernel  radial basis function
 * @param[in] points  #P by VDimension where to evaluate
 * @return            #P determinants of I + G(x)
 */
template <unsigned int VDimension>
Eigen::VectorXd
OneShotJacobianDeterminants(const PointMatrix<VDimension> & source,
                            const PointMatrix<VDimension> & target,
                            const RadialKernel & kernel,
                            const PointMatrix<VDimension> & points);

extern template Eigen::VectorXd
OneShotJacobianDeterminants<2>(const PointMatrix<2> &,
                               const PointMatrix<2> &,
                               const RadialKernel &,
                               const PointMatrix<2> &);
extern template Eigen::VectorXd
OneShotJacobianDeterminants<3>(const PointMatrix<3> &,
                               const PointMatrix<3> &,
                               const RadialKernel &,
                               const PointMatrix<3> &);

} // namespace foldfree

#include "ffOneShotDeformation.hxx"
