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
#include <optional>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace foldfree
{
namespace detail
{
// The certified box: the options' own, or the bounding box of the samples and constraint points with a margin.
template <unsigned int VDimension>
std::pair<VectorType<VDimension>, VectorType<VDimension>>
CertifiedBox(const CellCertificateOptions & options,
             const PointMatrix<VDimension> & samples,
             const PointMatrix<VDimension> & source)
{
  if (options.DomainLower.size() == Eigen::Index(VDimension) && options.DomainUpper.size() == Eigen::Index(VDimension))
  {
    return { options.DomainLower, options.DomainUpper };
  }
  VectorType<VDimension> lower = source.colwise().minCoeff().transpose();
  VectorType<VDimension> upper = source.colwise().maxCoeff().transpose();
  if (samples.rows() > 0)
  {
    lower = lower.cwiseMin(samples.colwise().minCoeff().transpose());
    upper = upper.cwiseMax(samples.colwise().maxCoeff().transpose());
  }
  const double margin = options.DomainMargin * (upper - lower).maxCoeff();
  return { lower.array() - margin, upper.array() + margin };
}

template <unsigned int VDimension>
bool
AllInside(const CellCertificate<VDimension> & certificate, const PointMatrix<VDimension> & points)
{
  for (Eigen::Index k = 0; k < points.rows(); ++k)
  {
    if (!certificate.Contains(points.row(k).transpose()))
    {
      return false;
    }
  }
  return true;
}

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

  // The certified domain: the given box, or the samples' and constraint points' bounding box with a margin. Points
  // inside it need no bound of their own: the cells cover every point of the box.
  std::optional<CellCertificate<VDimension>> certificate;
  bool pointBounds = true;
  if (options.Certificate.Enabled)
  {
    const auto box = detail::CertifiedBox<VDimension>(options.Certificate, result.Positions, source);
    certificate.emplace(options.Certificate, box.first, box.second);
    pointBounds = !detail::AllInside<VDimension>(*certificate, result.Positions) ||
                  !detail::AllInside<VDimension>(*certificate, source);
  }
  unsigned int shortSteps = 0;
  unsigned int legsPlanned = 0;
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
      // A leg through waypoints is done: plan the next one from here. A tolerance as long as the new leg would
      // finish it without a step and plan again forever, so such a leg (and any re-plan beyond the iteration limit)
      // goes straight to the targets: every later pass through here follows a counted step.
      plan = PlanWaypoints<VDimension>(constraints, target, crossingFraction);
      everRerouted.insert(plan.Pairs.begin(), plan.Pairs.end());
      if (++legsPlanned > options.MaximumIterations ||
          detail::MaximumDistance<VDimension>(plan.Targets, constraints) < options.Tolerance)
      {
        plan.Pairs.clear();
        plan.Targets = target;
      }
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
    double bound = std::numeric_limits<double>::infinity();
    std::string limitedBy = "samples";
    if (pointBounds)
    {
      bound = std::min(evaluation.StepLengthBound, StepLengthBound<VDimension>(interpolant, constraints));
    }
    if (certificate)
    {
      const double cellBound = certificate->StepLengthBound(interpolant, result.Map, 1.0 / options.SafetyFactor);
      if (cellBound < bound)
      {
        bound = cellBound;
        const CertificateSummary & limits = certificate->GetLastLimits();
        limitedBy = limits.LimitingStencil > 0 ? "stencils" : (limits.LimitingDistortion > 0 ? "distortion" : "det J");
      }
    }
    if (options.SafetyFactor * bound >= 1.0)
    {
      limitedBy = "full step";
    }
    const double proposed = std::min(1.0, options.SafetyFactor * bound);
    double delta = proposed;
    if (limited)
    {
      delta = options.StepLimiter(proposed, result.Positions, evaluation.Displacement);
      limitedBy = delta < proposed ? "step limiter" : limitedBy;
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
    if (certificate)
    {
      certificate->Advance(delta);
    }
    result.Map.AppendStep(std::move(interpolant), delta);

    IterationRecord record;
    record.Iteration = static_cast<unsigned int>(result.Iterations.size()) + 1;
    record.StepLength = delta;
    record.StepLengthBound = options.SafetyFactor * bound;
    record.LegResidual = legResidual;
    record.Residual = detail::MaximumDistance<VDimension>(target, constraints);
    record.MinimumStepDeterminant = minimumDeterminant;
    record.ReroutedPairs = static_cast<unsigned int>(plan.Pairs.size());
    record.LimitedBy = limitedBy;
    record.CertifiedCells = certificate ? certificate->GetNumberOfCells() : 0;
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
        if (certificate && certificate->GetLastLimits().LimitingDistortion > 0)
        {
          result.StopReason += " (the distortion bound K = " + std::to_string(options.Certificate.MaximumDistortion) +
                               " held the steps back)";
        }
        break;
      }
      plan = std::move(replanned);
      shortSteps = 0;
    }
  }
  result.ConstraintPositions = constraints;
  result.Residual = detail::MaximumDistance<VDimension>(target, constraints);
  result.ReroutedPairs = static_cast<unsigned int>(everRerouted.size());
  if (certificate)
  {
    result.Certificate = certificate->Summary();
    result.Map.SetCertificate(result.Certificate);
  }
  return result;
}

} // namespace foldfree
