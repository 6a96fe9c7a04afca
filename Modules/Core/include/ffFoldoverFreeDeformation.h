#pragma once

#include "ffCellCertificate.h"
#include "ffCompositeMap.h"
#include "ffPointMatrix.h"
#include "ffRadialKernel.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace foldfree
{

/** What the iteration did in one step; the solver's per-iteration record. */
struct IterationRecord
{
  unsigned int Iteration{ 0 };
  /** delta actually taken. */
  double StepLength{ 0.0 };
  /** safety * min delta(x) over samples and constraint points (Eq. 4.15) before clamping to 1. */
  double StepLengthBound{ 0.0 };
  /** max_i |C_i - C_i*| to the final targets after the step. */
  double Residual{ 0.0 };
  /** max_i |C_i - T_i| to this leg's targets (waypoints or final targets) before the step. */
  double LegResidual{ 0.0 };
  /** min over the samples of det(I + delta G): this step's own Jacobian determinant. */
  double MinimumStepDeterminant{ 1.0 };
  /** Number of constraint pairs heading to waypoints in this step. */
  unsigned int ReroutedPairs{ 0 };
  /** What set this step's length: "full step", "det J" (the continuum certificate), "stencils", "distortion",
   * "samples" (Eq. 4.15 at points outside the certified box) or "step limiter". */
  std::string LimitedBy;
  /** Cells of the certificate after this step's refinement (0 when the certificate is off). */
  std::size_t CertifiedCells{ 0 };
  double Seconds{ 0.0 };
};

/** Options of FoldoverFreeDeformation; defaults are the ones DESIGN.md measured. */
struct FoldoverFreeDeformationOptions
{
  RadialKernel Kernel{};
  /** s in delta = min(1, s min_x delta(x)); must lie in (0, 1) for the strict bound to hold. */
  double SafetyFactor{ 0.9 };
  /** The iteration stops when every constraint point is this close to its target (units of the points). */
  double Tolerance{ 1e-3 };
  unsigned int MaximumIterations{ 100 };
  /** Reroute pairs whose straight paths would cross (Sec. 3.4.4); off reproduces the thesis' soft stop. */
  bool RerouteCrossingPaths{ true };
  /** Closest approach, as a fraction of pair distance, below which a pair is rerouted (see PlanWaypoints). */
  double CrossingFraction{ 0.35 };
  /** A run of StallIterations steps shorter than StallStepLength counts as a stall: the solver replans with a
   * doubled CrossingFraction, and stops (not converged) if that reroutes nothing new. */
  double StallStepLength{ 1e-3 };
  unsigned int StallIterations{ 5 };
  /** The certificate over the whole domain (cells, not points); see CellCertificateOptions::Enabled. */
  CellCertificateOptions Certificate{};
  /** Optional: may shorten a proposed step (e.g. until no mesh element inverts); gets the proposed delta, the
   * current sample positions and their displacements, returns the delta to take (0 < result <= proposed). */
  std::function<double(double, const PointMatrixRef &, const PointMatrixRef &)> StepLimiter{};
  /** Optional: called after every step (progress reporting). */
  std::function<void(const IterationRecord &)> Observer{};

  /** Throws InputError for values outside their ranges, naming the option. */
  void
  Validate() const;
};

/** \class DeformationResult
 * \brief Everything the iteration produced. Converged says whether every target was reached within Tolerance;
 * when it is false, Residual and StopReason say honestly how far it got and why it stopped.
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
struct DeformationResult
{
  CompositeMap<VDimension> Map;
  /** #X by VDimension: the samples after the deformation. */
  PointMatrix<VDimension> Positions;
  /** #X: sum over steps of log det(I + delta G) at each sample; exp of it is det J of the composite map. */
  Eigen::VectorXd LogJacobianDeterminant;
  /** #C by VDimension: where the constraint points ended. */
  PointMatrix<VDimension> ConstraintPositions;
  std::vector<IterationRecord> Iterations;
  bool Converged{ false };
  /** max_i |C_i - C_i*| at the end. */
  double Residual{ 0.0 };
  /** Distinct constraint pairs that were rerouted through waypoints at some point. */
  unsigned int ReroutedPairs{ 0 };
  std::string StopReason;
  /** What the cell certificate certified (Enabled false when it was off). */
  CertificateSummary Certificate;

  /** min over the samples of det J (exp of the accumulated log), 1 without samples. */
  double
  MinimumJacobianDeterminant() const;
};

/** \class FoldoverFreeDeformation
 * \brief The iterative foldover-free RBF deformation of thesis Sec. 4.2, with DESIGN.md's corrections: the
 * rigorous step length evaluated at every sample and constraint point, and rerouting of crossing paths.
 *
 * Each iteration fits the RBF to the full remaining displacement of the constraint points (Eq. 4.5), takes
 * the step length delta = min(1, s delta*) and moves samples by delta Delta u(x) and constraint points by
 * delta Delta c. With the cell certificate (the default) delta* is certified over the whole domain box, not at
 * points: det J > 0 of the composite map everywhere in it, difference stencils up to Certificate.StencilSpacing
 * keep their orientation, and the singular values of J stay in [1/K, K] (CellCertificate). Without it, delta* is
 * Eq. 4.15 at every sample and constraint point, which certifies those points only.
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
class FoldoverFreeDeformation
{
public:
  using PointMatrixType = PointMatrix<VDimension>;

  explicit FoldoverFreeDeformation(FoldoverFreeDeformationOptions options = {});

  const FoldoverFreeDeformationOptions &
  GetOptions() const
  {
    return m_Options;
  }

  /** Deforms the samples so that `source` lands on `target`. Throws InputError on invalid input (count
   * mismatch, NaN, too few, coincident or degenerate points, invalid options).
   * @param[in] samples  #X by VDimension points the step length is checked at and that are moved (taken by value:
   *                     pass an rvalue to let the result's Positions reuse its storage)
   * @param[in] source   #C by VDimension constraint points C^(0)
   * @param[in] target   #C by VDimension their targets C*
   */
  DeformationResult<VDimension>
  Solve(PointMatrixType samples, const PointMatrixType & source, const PointMatrixType & target) const;

private:
  FoldoverFreeDeformationOptions m_Options;
};

/** Progress of a solve in [0, 1], for progress events: the residual falls from `initial` towards `tolerance`,
 * counted on a log scale, since the late steps (delta = 1 or close) remove most of what is left. */
inline double
ResidualProgress(double initial, double residual, double tolerance)
{
  if (!(initial > tolerance) || !(residual > tolerance))
  {
    return 1.0;
  }
  const double fraction = std::log(initial / residual) / std::log(initial / tolerance);
  return fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction);
}

/** One-shot form of FoldoverFreeDeformation::Solve. */
template <unsigned int VDimension>
DeformationResult<VDimension>
DeformFoldoverFree(PointMatrix<VDimension> samples,
                   const PointMatrix<VDimension> & source,
                   const PointMatrix<VDimension> & target,
                   const FoldoverFreeDeformationOptions & options = {})
{
  return FoldoverFreeDeformation<VDimension>(options).Solve(std::move(samples), source, target);
}

extern template struct DeformationResult<2>;
extern template struct DeformationResult<3>;
extern template class FoldoverFreeDeformation<2>;
extern template class FoldoverFreeDeformation<3>;

} // namespace foldfree

#include "ffFoldoverFreeDeformation.hxx"
