#pragma once

#include "ffCellCertificate.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace foldfree
{

template <unsigned int VDimension>
CellCertificate<VDimension>::CellCertificate(const CellCertificateOptions & options,
                                             const VectorT & lower,
                                             const VectorT & upper)
  : m_Options(options), m_Lower(lower), m_Upper(upper)
{
  m_Options.Validate();
  const VectorT extent = (upper - lower).cwiseMax(0.0);
  const double largest = std::max(extent.maxCoeff(), 1e-300);
  m_CertifyStencils = m_Options.StencilSpacing > 0.0;
  // Every segment of a voxel's stencils stays within sqrt(2) h of it in 3-D (the central tetrahedra's edges to
  // offsets like (1, 1, 0)) and within h in 2-D (corner stencils and central differences).
  m_Dilation = (VDimension == 3 ? std::sqrt(2.0) : 1.0) * m_Options.StencilSpacing;
  // ||W||_F / sigma_min(W) of the stencils' undeformed edge matrices: sqrt(6) for the central tetrahedra (edges
  // (1,1,0), (0,1,1), (1,0,1), singular values 2, 1, 1), sqrt(n) for the corners and central differences.
  m_Conditioning = (VDimension == 3 ? std::sqrt(6.0) : std::sqrt(2.0)) * m_Options.StencilAnisotropy;
  const double side = largest / double(m_Options.InitialCellsPerAxis);
  std::array<Eigen::Index, VDimension> counts{};
  VectorT halfWidth;
  Eigen::Index total = 1;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    counts[d] = std::max<Eigen::Index>(1, Eigen::Index(std::ceil(extent(d) / side - 1e-9)));
    halfWidth(d) = 0.5 * extent(d) / double(counts[d]);
    total *= counts[d];
  }
  m_MinimumHalfWidth =
    std::max(0.5 * m_Options.StencilSpacing, 0.5 * side / std::ldexp(1.0, int(m_Options.MaximumDepth)));
  m_Cells.reserve(std::size_t(total));
  std::array<Eigen::Index, VDimension> index{};
  for (Eigen::Index k = 0; k < total; ++k)
  {
    Eigen::Index rest = k;
    VectorT centre;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      index[d] = rest % counts[d];
      rest /= counts[d];
      centre(d) = lower(d) + (2.0 * double(index[d]) + 1.0) * halfWidth(d);
    }
    m_Cells.push_back(MakeCell(centre, halfWidth, 0));
  }
}

namespace detail
{
// Smallest and largest singular value of a small square matrix.
template <unsigned int VDimension>
std::pair<double, double>
SingularValueRange(const SquareMatrixType<VDimension> & m)
{
  const Eigen::SelfAdjointEigenSolver<SquareMatrixType<VDimension>> eigen(m.transpose() * m, Eigen::EigenvaluesOnly);
  const double low = std::sqrt(std::max(0.0, eigen.eigenvalues().minCoeff()));
  const double high = std::sqrt(std::max(0.0, eigen.eigenvalues().maxCoeff()));
  // Rounding of the eigensolver, outwards.
  return { low - 1e-12 * high, high * (1.0 + 1e-12) };
}
} // namespace detail

template <unsigned int VDimension>
auto
CellCertificate<VDimension>::MakeCell(const VectorT & centre, const VectorT & halfWidth, unsigned int depth) const
  -> Cell
{
  Cell cell;
  cell.Centre = centre;
  cell.HalfWidth = halfWidth;
  cell.Depth = depth;
  cell.Position = centre;
  cell.Radius = halfWidth.norm() + m_Dilation;
  cell.InitialRadius = cell.Radius;
  return cell;
}

template <unsigned int VDimension>
bool
CellCertificate<VDimension>::Contains(const VectorT & point) const
{
  return (point.array() >= m_Lower.array()).all() && (point.array() <= m_Upper.array()).all();
}

template <unsigned int VDimension>
bool
CellCertificate<VDimension>::Certifies(const Cell & cell) const
{
  return m_CertifyStencils && !cell.Cone && !cell.StencilsDropped;
}

template <unsigned int VDimension>
auto
CellCertificate<VDimension>::Evaluate(const Cell & cell, const RBFInterpolant<VDimension> & interpolant) const
  -> CellStep
{
  constexpr double infinity = std::numeric_limits<double>::infinity();
  CellStep step;
  step.Bound = BoundGradientOnBall<VDimension>(interpolant, cell.Position, cell.Radius);
  const double g = step.Bound.GradientNorm;
  const double w = step.Bound.Variation;
  const double mu = step.Bound.SymmetricMinimum;
  step.Limit = infinity;
  step.PointLimit = infinity;
  const auto consider = [&step](double limit, double pointLimit, int reason)
  {
    if (limit < step.Limit)
    {
      step.Limit = limit;
      step.Reason = reason;
    }
    step.PointLimit = std::min(step.PointLimit, pointLimit);
  };
  // The largest delta with a + delta b >= 0 for an affine condition that holds at delta = 0 (a >= 0).
  const auto reach = [infinity](double a, double b) { return b < 0.0 ? std::max(a, 0.0) / -b : infinity; };
  // det(I + delta G(x)) > 0 on the ball: sigma_min(I + delta G(x)) >= 1 + delta (mu - w).
  consider(reach(1.0, mu - w), reach(1.0, mu), 0);
  const double sigma = cell.ReferenceMinimum;
  const double norm = cell.ReferenceNorm;
  const double beta = cell.Deviation;
  // beta after the step, as an affine function of delta: beta + delta growth (||I + delta G|| <= 1 + delta g).
  const double growth = (g + w) * beta + w * norm;
  const double k = m_Options.MaximumStepDistortion;
  if (std::isfinite(k))
  {
    // 1 + delta (mu - w) >= 1/k and ||I + delta G|| + delta w <= 1 + delta (g + w) <= k.
    consider(reach(1.0 - 1.0 / k, mu - w), reach(1.0 - 1.0 / k, mu), 3);
    consider(reach(k - 1.0, -(g + w)), reach(k - 1.0, -g), 3);
  }
  const double K = m_Options.MaximumDistortion;
  // At a biharmonic centre J depends on the direction (a cone point); the distortion bound is kept off those cells,
  // where det J > 0 still holds (the condition above), and their range is reported apart.
  if (std::isfinite(K) && !cell.Cone && !step.Bound.ContainsCusp)
  {
    // Either bound may hold each side: the reference's (R +- beta) or the product of the steps'.
    const double up =
      std::max(reach(K - norm - beta, -(g * norm + growth)), reach(K / cell.SingularUpper - 1.0, -(g + w)));
    const double down =
      std::max(reach(sigma - beta - 1.0 / K, mu * sigma - growth), reach(1.0 - 1.0 / (K * cell.SingularLower), mu - w));
    const double upPoint = reach(K - norm, -g * norm);
    const double downPoint = reach(sigma - 1.0 / K, mu * sigma);
    consider(up, upPoint, 2);
    consider(down, downPoint, 2);
  }
  if (Certifies(cell) && !step.Bound.ContainsCusp)
  {
    // sigma_min(R') - kappa beta' >= (1 + delta mu) sigma - kappa (beta + delta growth) > 0.
    const double kappa = m_Conditioning;
    const double stencil = reach(sigma - kappa * beta, mu * sigma - kappa * growth);
    const double others = std::min(step.Limit, 1.0 / m_Options.StencilStepFraction);
    if (stencil >= m_Options.StencilStepFraction * others)
    {
      consider(stencil, reach(sigma, mu * sigma), 1);
    }
    else
    {
      step.DropStencils = true;
    }
  }
  return step;
}

template <unsigned int VDimension>
void
CellCertificate<VDimension>::Apply(Cell & cell,
                                   const BallGradientBound<VDimension> & bound,
                                   double delta,
                                   bool dropStencils)
{
  cell.StencilsDropped = cell.StencilsDropped || dropStencils;
  const double w = bound.Variation;
  const MatrixT step = MatrixT::Identity() + delta * bound.Gradient;
  const double stepNorm = detail::SingularValueRange<VDimension>(step).second;
  const double grow = stepNorm + delta * w;
  cell.Position += delta * bound.Displacement;
  cell.Cone = cell.Cone || bound.ContainsCusp;
  // J' - R' = (I + delta G(x)) (J - R) + delta (G(x) - G) R.
  cell.Deviation = grow * cell.Deviation + delta * w * cell.ReferenceNorm;
  cell.Reference = step * cell.Reference;
  const auto range = detail::SingularValueRange<VDimension>(cell.Reference);
  cell.ReferenceMinimum = range.first;
  cell.ReferenceNorm = range.second;
  // The image of the ball: the product of the steps' Lipschitz bounds, or J's bound over it times the radius.
  cell.Radius = std::min(cell.Radius * grow, (cell.ReferenceNorm + cell.Deviation) * cell.InitialRadius);
  cell.SingularUpper *= grow;
  cell.SingularLower *= 1.0 + delta * (bound.SymmetricMinimum - w);
}

template <unsigned int VDimension>
bool
CellCertificate<VDimension>::CanSplit(const Cell & cell) const
{
  return cell.Splittable && cell.Depth < m_Options.MaximumDepth && cell.HalfWidth.maxCoeff() > m_MinimumHalfWidth;
}

template <unsigned int VDimension>
double
CellCertificate<VDimension>::StepLengthBound(const RBFInterpolant<VDimension> & interpolant,
                                             const CompositeMap<VDimension> & map,
                                             double wanted)
{
  constexpr unsigned int children = 1u << VDimension;
  m_Steps.resize(m_Cells.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_Cells.size(), 64),
                    [&](const tbb::blocked_range<std::size_t> & range)
                    {
                      for (std::size_t k = range.begin(); k != range.end(); ++k)
                      {
                        m_Steps[k] = Evaluate(m_Cells[k], interpolant);
                      }
                    });
  const auto smallest = [this]()
  {
    double best = std::numeric_limits<double>::infinity();
    for (const CellStep & step : m_Steps)
    {
      best = std::min(best, step.Limit);
    }
    return best;
  };
  for (unsigned int round = 0; round <= 4 * m_Options.MaximumDepth; ++round)
  {
    const double best = smallest();
    if (!(best < wanted))
    {
      break;
    }
    // The cells that hold the step back, and whose bound would be looser at a smaller size.
    const double threshold = std::min(wanted, 1.5 * best);
    std::vector<std::size_t> candidates;
    for (std::size_t k = 0; k < m_Cells.size(); ++k)
    {
      if (m_Steps[k].Limit <= threshold && m_Steps[k].PointLimit > 1.25 * m_Steps[k].Limit && CanSplit(m_Cells[k]))
      {
        candidates.push_back(k);
      }
    }
    const std::size_t room = m_Options.MaximumCells > m_Cells.size() ? m_Options.MaximumCells - m_Cells.size() : 0;
    candidates.resize(std::min(candidates.size(), room / (children - 1)));
    if (candidates.empty())
    {
      break;
    }
    std::vector<Cell> born(candidates.size() * children);
    std::vector<CellStep> bornSteps(born.size());
    std::vector<char> accepted(candidates.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), 1),
                      [&](const tbb::blocked_range<std::size_t> & range)
                      {
                        for (std::size_t c = range.begin(); c != range.end(); ++c)
                        {
                          const Cell & parent = m_Cells[candidates[c]];
                          const VectorT half = 0.5 * parent.HalfWidth;
                          bool valid = true;
                          double worst = std::numeric_limits<double>::infinity();
                          for (unsigned int child = 0; child < children && valid; ++child)
                          {
                            VectorT centre = parent.Centre;
                            for (unsigned int d = 0; d < VDimension; ++d)
                            {
                              centre(d) += ((child >> d) & 1u) ? half(d) : -half(d);
                            }
                            Cell & cell = born[c * children + child];
                            cell = MakeCell(centre, half, parent.Depth + 1);
                            // Replay the steps taken so far on the smaller cell: the same recurrences, tighter balls.
                            for (std::size_t s = 0; s < map.GetNumberOfSteps() && valid; ++s)
                            {
                              const auto & step = map.GetStep(s);
                              Apply(cell,
                                    BoundGradientOnBall<VDimension>(step.Interpolant, cell.Position, cell.Radius),
                                    step.StepLength);
                              valid = cell.LowerSingularValue() > 0.0;
                              if (Certifies(cell) && !(cell.ReferenceMinimum > m_Conditioning * cell.Deviation))
                              {
                                cell.StencilsDropped = true;
                              }
                            }
                            if (valid)
                            {
                              bornSteps[c * children + child] = Evaluate(cell, interpolant);
                              worst = std::min(worst, bornSteps[c * children + child].Limit);
                            }
                          }
                          // A split that is not better everywhere keeps the parent (bounds need not shrink
                          // monotonically).
                          accepted[c] = valid && worst > m_Steps[candidates[c]].Limit;
                        }
                      });
    std::vector<Cell> cells;
    std::vector<CellStep> steps;
    cells.reserve(m_Cells.size() + born.size());
    steps.reserve(cells.capacity());
    std::vector<char> replaced(m_Cells.size(), 0);
    bool any = false;
    for (std::size_t c = 0; c < candidates.size(); ++c)
    {
      if (accepted[c])
      {
        replaced[candidates[c]] = 1;
        any = true;
      }
      else
      {
        m_Cells[candidates[c]].Splittable = false; // not split again
      }
    }
    if (!any)
    {
      continue;
    }
    for (std::size_t k = 0; k < m_Cells.size(); ++k)
    {
      if (!replaced[k])
      {
        cells.push_back(m_Cells[k]);
        steps.push_back(m_Steps[k]);
      }
    }
    for (std::size_t c = 0; c < candidates.size(); ++c)
    {
      if (accepted[c])
      {
        for (unsigned int child = 0; child < children; ++child)
        {
          cells.push_back(born[c * children + child]);
          steps.push_back(bornSteps[c * children + child]);
        }
        ++m_Refinements;
      }
    }
    m_Cells = std::move(cells);
    m_Steps = std::move(steps);
  }
  // Cells refused once may split again at a later step, when the bounds have changed.
  for (Cell & cell : m_Cells)
  {
    cell.Splittable = true;
  }
  const double best = smallest();
  m_LastLimits = {};
  for (const CellStep & step : m_Steps)
  {
    if (step.Limit <= best * (1.0 + 1e-9))
    {
      (step.Reason == 0 || step.Reason == 3
         ? m_LastLimits.LimitingContinuum
         : (step.Reason == 1 ? m_LastLimits.LimitingStencil : m_LastLimits.LimitingDistortion))++;
    }
  }
  return best;
}

template <unsigned int VDimension>
void
CellCertificate<VDimension>::Advance(double delta)
{
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_Cells.size(), 256),
                    [&](const tbb::blocked_range<std::size_t> & range)
                    {
                      for (std::size_t k = range.begin(); k != range.end(); ++k)
                      {
                        Apply(m_Cells[k], m_Steps[k].Bound, delta, m_Steps[k].DropStencils);
                      }
                    });
}

template <unsigned int VDimension>
CertificateSummary
CellCertificate<VDimension>::Summary() const
{
  CertificateSummary summary = m_LastLimits;
  summary.Enabled = true;
  summary.DomainLower = m_Lower;
  summary.DomainUpper = m_Upper;
  summary.StencilSpacing = m_Options.StencilSpacing;
  summary.StencilAnisotropy = m_Options.StencilAnisotropy;
  summary.MaximumDistortion = m_Options.MaximumDistortion;
  summary.Cells = m_Cells.size();
  summary.Refinements = m_Refinements;
  summary.SingularValueLower = std::numeric_limits<double>::infinity();
  summary.SingularValueUpper = 0.0;
  summary.StencilLower = std::numeric_limits<double>::infinity();
  double certifiedVolume = 0.0;
  double totalVolume = 0.0;
  for (const Cell & cell : m_Cells)
  {
    const double volume = cell.HalfWidth.prod();
    totalVolume += volume;
    summary.StencilDroppedCells += cell.StencilsDropped;
    summary.Depth = std::max(summary.Depth, cell.Depth);
    if (cell.Cone)
    {
      ++summary.ConeCells;
      summary.ConeSingularValueLower = std::min(summary.ConeSingularValueLower, cell.LowerSingularValue());
      summary.ConeSingularValueUpper = std::max(summary.ConeSingularValueUpper, cell.UpperSingularValue());
    }
    else
    {
      summary.SingularValueLower = std::min(summary.SingularValueLower, cell.LowerSingularValue());
      summary.SingularValueUpper = std::max(summary.SingularValueUpper, cell.UpperSingularValue());
    }
    if (Certifies(cell))
    {
      certifiedVolume += volume;
      summary.StencilLower = std::min(
        summary.StencilLower, (cell.ReferenceMinimum - m_Conditioning * cell.Deviation) / cell.ReferenceMinimum);
    }
  }
  summary.StencilCertifiedFraction = totalVolume > 0.0 ? certifiedVolume / totalVolume : 0.0;
  return summary;
}

} // namespace foldfree
