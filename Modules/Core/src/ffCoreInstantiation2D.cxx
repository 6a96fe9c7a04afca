// Explicit instantiation for 2-D (ANTs-style, one translation unit per dimension): users of the headers see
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
template class RBFInterpolant<2>;
template class CompositeMap<2>;
template class CellCertificate<2>;
template BallGradientBound<2>
BoundGradientOnBall<2>(const RBFInterpolant<2> &, const VectorType<2> &, double);
template struct DeformationResult<2>;
template class FoldoverFreeDeformation<2>;
template StepEvaluation<2>
EvaluateStep<2>(const RBFInterpolant<2> &, const PointMatrix<2> &);
template void
EvaluateStep<2>(const RBFInterpolant<2> &, const PointMatrix<2> &, StepEvaluation<2> &);
template double
StepLengthBound<2>(const RBFInterpolant<2> &, const PointMatrix<2> &);
template Eigen::VectorXd
OneShotJacobianDeterminants<2>(const PointMatrix<2> &,
                               const PointMatrix<2> &,
                               const RadialKernel &,
                               const PointMatrix<2> &);
} // namespace foldfree
