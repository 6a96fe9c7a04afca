#pragma once

#include "ffRBFInterpolant.h"

#include <limits>

namespace foldfree
{

/** \class StepEvaluation
 * \brief What one fused pass over the samples computes for one iteration, before the step length is known.
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
struct StepEvaluation
{
  /** #X by VDimension: Delta u at each sample (Eq. 4.6). */
  PointMatrix<VDimension> Displacement;
  /** #X by VDimension: DeterminantPolynomial of G at each sample, so det(I + delta G) costs n multiply-adds. */
  PointMatrix<VDimension> DeterminantCoefficients;
  /** min over the samples of PointStepLength (Eq. 4.15); +infinity if the displacement is constant. */
  double StepLengthBound{ std::numeric_limits<double>::infinity() };
};

/** One multi-threaded pass (TBB) over the samples: displacement, gradient, pointwise step length and the
 * determinant polynomial, fused so the samples and centres are read once per iteration.
 * @param[in] interpolant  this iteration's RBF (Eq. 4.5)
 * @param[in] samples      #X by VDimension current sample positions
 */
template <unsigned int VDimension>
StepEvaluation<VDimension>
EvaluateStep(const RBFInterpolant<VDimension> & interpolant, const PointMatrix<VDimension> & samples);

/** As above, into `evaluation`, whose storage is reused when it already has the samples' size (the iteration
 * calls this once per step on the same samples). */
template <unsigned int VDimension>
void
EvaluateStep(const RBFInterpolant<VDimension> & interpolant,
             const PointMatrix<VDimension> & samples,
             StepEvaluation<VDimension> & evaluation);

/** min over `points` of PointStepLength, without storing anything per point (e.g. at the constraint points). */
template <unsigned int VDimension>
double
StepLengthBound(const RBFInterpolant<VDimension> & interpolant, const PointMatrix<VDimension> & points);

extern template StepEvaluation<2>
EvaluateStep<2>(const RBFInterpolant<2> &, const PointMatrix<2> &);
extern template StepEvaluation<3>
EvaluateStep<3>(const RBFInterpolant<3> &, const PointMatrix<3> &);
extern template void
EvaluateStep<2>(const RBFInterpolant<2> &, const PointMatrix<2> &, StepEvaluation<2> &);
extern template void
EvaluateStep<3>(const RBFInterpolant<3> &, const PointMatrix<3> &, StepEvaluation<3> &);
extern template double
StepLengthBound<2>(const RBFInterpolant<2> &, const PointMatrix<2> &);
extern template double
StepLengthBound<3>(const RBFInterpolant<3> &, const PointMatrix<3> &);

} // namespace foldfree

#include "ffStepEvaluation.hxx"
