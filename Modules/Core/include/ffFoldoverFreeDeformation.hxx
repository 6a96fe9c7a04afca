#pragma once

#include "ffFoldoverFreeDeformation.h"
#include "ffConstraintRerouting.h"
#include "ffConstraintValidation.h"
#include "ffInputError.h"
#include "ffStepEvaluation.h"
#include "ffStepLength.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace foldfree
{
namespace detail
{
template <unsigned int VDimension>
double
MaximumDistance(const PointMatrix<VDimension> & a, const PointMatrix<VDimension> & b)
{
  return a.rows() == 0 ? 0.0 : (a - b).rowwise().norm().maxCoeff();
}
} // namespace detail

template <unsigned int VDimension>
double
DeformationResult<VDimension>::MinimumJacobianDeterminant() const
{
  return LogJacobianDeterminant.size() == 0 ? 1.0 : std::exp(LogJacobianDeterminant.minCoeff());
}

template <unsigned int VDimension>
FoldoverFreeDeformation<VDimension>::FoldoverFreeDeformation(FoldoverFreeDeformationOptions options)
  : m_Options(std::move(options))
{
  m_Options.Validate();
}

template <unsigned int VDimension>
DeformationResult<VDimension>
FoldoverFreeDeformation<VDimension>::Solve(PointMatrixType samples,
                                           const PointMatrixType & source,
                                           const PointMatrixType & target) const
{
  ValidateConstraintPairs<VDimension>(source, target);
  for (Eigen::Index k = 0; k < samples.rows(); ++k)
  {
    if (!samples.row(k).allFinite())
    {
      std::ostringstream message;
      message << "sample point " << k << " has a coordinate that is NaN or infinite";
      throw InputError(message.str());
    }
  }

  const FoldoverFreeDeformationOptions & options = m_Options;
  DeformationResult<VDimension> result;
  result.LogJacobianDeterminant = Eigen::VectorXd::Zero(samples.rows());
  result.Positions = std::move(samples);
  PointMatrixType constraints = source;

  double crossingFraction = options.CrossingFraction;
  WaypointPlan<VDimension> plan;
  plan.Targets = target;
  if (options.RerouteCrossingPaths)
  {
    plan = PlanWaypoints<VDimension>(constraints, target, crossingFraction);
  }
  std::set<std::pair<Eigen::Index, Eigen::Index>> everRerouted(plan.Pairs.begin(), plan.Pairs.end());
  unsigned int shortSteps = 0;
  StepEvaluation<VDimension> evaluation;
  const bool limited = static_cast<bool>(options.StepLimiter);

  while (true)
  {
    const double legResidual = detail::MaximumDistance<VDimension>(plan.Targets, constraints);
    if (legResidual < options.Tolerance)
    {
      if (plan.Pairs.empty())
      {
        result.Converged = true;
        result.StopReason = "every constraint point is within tolerance of its target";
        break;
      }
      // A leg through waypoints is done: plan the next one from here.
      plan = PlanWaypoints<VDimension>(constraints, target, crossingFraction);
      everRerouted.insert(plan.Pairs.begin(), plan.Pairs.end());
      continue;
    }
    if (result.Iterations.size() >= options.MaximumIterations)
    {
      result.StopReason = "iteration limit reached";
      break;
    }
    const auto start = std::chrono::steady_clock::now();

    // Step 1: the RBF of the full remaining displacement (Eq. 4.5).
    const PointMatrixType displacement = plan.Targets - constraints;
    RBFInterpolant<VDimension> interpolant;
    interpolant.Fit(constraints, displacement, options.Kernel);

    // Steps 2-3: displacement, gradient and step length at every sample and constraint point (Eq. 4.6, 4.7,
    // 4.15). The thesis checks only the constraint points; DESIGN.md measured folds that way.
    EvaluateStep<VDimension>(interpolant, result.Positions, evaluation);
    const double bound = std::min(evaluation.StepLengthBound, StepLengthBound<VDimension>(interpolant, constraints));
    const double proposed = std::min(1.0, options.SafetyFactor * bound);
    double delta = proposed;
    if (limited)
    {
      delta = options.StepLimiter(proposed, result.Positions, evaluation.Displacement);
      if (!(delta > 0.0) || delta > proposed)
      {
        throw std::logic_error("FoldoverFreeDeformationOptions::StepLimiter must return a step in (0, proposed]");
      }
    }

    // Step 4: move samples and constraint points; accumulate log det of this step (chain rule for det J).
    const double minimumDeterminant = tbb::parallel_reduce(
      tbb::blocked_range<Eigen::Index>(0, result.Positions.rows(), 4096),
      1.0,
      [&](const tbb::blocked_range<Eigen::Index> & range, double minimum)
      {
        for (Eigen::Index k = range.begin(); k != range.end(); ++k)
        {
          const double determinant = EvaluateDeterminantPolynomial(evaluation.DeterminantCoefficients.row(k), delta);
          minimum = std::min(minimum, determinant);
          result.LogJacobianDeterminant(k) += std::log(determinant);
          result.Positions.row(k) += delta * evaluation.Displacement.row(k);
        }
        return minimum;
      },
      [](double a, double b) { return std::min(a, b); });
    if (!(minimumDeterminant > 0.0))
    {
      // Gerschgorin forbids this for delta below the bound; reaching it means a broken invariant, not bad input.
      std::ostringstream message;
      message << "foldover-free invariant violated: det(I + delta G) = " << minimumDeterminant << " at delta " << delta
              << " (bound " << bound << ")";
      throw std::logic_error(message.str());
    }
    constraints += delta * displacement;
    result.Map.AppendStep(std::move(interpolant), delta);

    IterationRecord record;
    record.Iteration = static_cast<unsigned int>(result.Iterations.size()) + 1;
    record.StepLength = delta;
    record.StepLengthBound = options.SafetyFactor * bound;
    record.LegResidual = legResidual;
    record.Residual = detail::MaximumDistance<VDimension>(target, constraints);
    record.MinimumStepDeterminant = minimumDeterminant;
    record.ReroutedPairs = static_cast<unsigned int>(plan.Pairs.size());
    record.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.Iterations.push_back(record);
    if (options.Observer)
    {
      options.Observer(record);
    }

    // Step 5 guard: a run of vanishing steps means the paths block each other (Fig. 3-3 / 4-4).
    shortSteps = delta < options.StallStepLength ? shortSteps + 1 : 0;
    if (shortSteps >= options.StallIterations)
    {
      if (!options.RerouteCrossingPaths)
      {
        result.StopReason = "stalled: steps shorter than the stall step length (rerouting is off)";
        break;
      }
      crossingFraction = std::min(0.95, 2.0 * crossingFraction);
      WaypointPlan<VDimension> replanned = PlanWaypoints<VDimension>(constraints, target, crossingFraction);
      bool anyNew = false;
      for (const auto & pair : replanned.Pairs)
      {
        anyNew = everRerouted.insert(pair).second || anyNew;
      }
      if (!anyNew)
      {
        result.StopReason = "stalled: steps shorter than the stall step length and no pair left to reroute";
        break;
      }
      plan = std::move(replanned);
      shortSteps = 0;
    }
  }
  result.ConstraintPositions = constraints;
  result.Residual = detail::MaximumDistance<VDimension>(target, constraints);
  result.ReroutedPairs = static_cast<unsigned int>(everRerouted.size());
  return result;
}

} // namespace foldfree
