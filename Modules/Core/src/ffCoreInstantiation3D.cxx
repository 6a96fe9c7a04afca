// Explicit instantiation for 3-D (ANTs-style, one translation unit per dimension): users of the headers see
// the extern template declarations and do not compile the hot loops again.
#include "ffBallGradientBound.h"
#include "ffCellCertificate.h"
#include "ffCompositeMap.h"
#include "ffFoldoverFreeDeformation.h"
#include "ffOneShotDeformation.h"
#include "ffRBFInterpolant.h"
#include "ffStepEvaluation.h"

namespace foldfree
{
template class RBFInterpolant<3>;
template class CompositeMap<3>;
template class CellCertificate<3>;
template BallGradientBound<3>
BoundGradientOnBall<3>(const RBFInterpolant<3> &, const VectorType<3> &, double);
template struct DeformationResult<3>;
template class FoldoverFreeDeformation<3>;
template StepEvaluation<3>
EvaluateStep<3>(const RBFInterpolant<3> &, const PointMatrix<3> &);
template void
EvaluateStep<3>(const RBFInterpolant<3> &, const PointMatrix<3> &, StepEvaluation<3> &);
template double
StepLengthBound<3>(const RBFInterpolant<3> &, const PointMatrix<3> &);
template Eigen::VectorXd
OneShotJacobianDeterminants<3>(const PointMatrix<3> &,
                               const PointMatrix<3> &,
                               const RadialKernel &,
                               const PointMatrix<3> &);
} // namespace foldfree
