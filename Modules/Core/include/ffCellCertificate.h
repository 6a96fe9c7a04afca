#pragma once

#include "ffBallGradientBound.h"
#include "ffCertificateSummary.h"
#include "ffCompositeMap.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace foldfree
{

/** Options of the cell certificate (FoldoverFreeDeformationOptions::Certificate). */
struct CellCertificateOptions
{
  /** On: the step is certified over the whole domain box. Off (the Core's default, kept by the mesh and 2-D modules,
   * which check their own elements): the step length is Eq. 4.15 at the samples and constraint points only. The image
   * filter and `foldfree warp` turn it on. */
  bool Enabled{ false };
  /** The certified domain, an axis-aligned box in the original (fixed) space. Empty (the default): the bounding box of
   * the samples and the constraint points, grown by DomainMargin of its largest side on every side. */
  Eigen::VectorXd DomainLower{};
  Eigen::VectorXd DomainUpper{};
  double DomainMargin{ 0.05 };
  /** Largest grid spacing h whose finite-difference stencils (central differences, the corner and central tetrahedra
   * of Liu et al. 2024) are certified to keep their orientation, on every grid of spacing <= h placed anywhere in the
   * domain. 0: the continuum only (det J > 0 everywhere, no stencil certified). */
  double StencilSpacing{ 0.0 };
  /** Largest ratio of the spacings of one certified grid (1: isotropic). */
  double StencilAnisotropy{ 1.0 };
  /** K: every singular value of the composite Jacobian stays in [1/K, K] over the whole domain (bounded distortion);
   * +infinity: no bound. */
  double MaximumDistortion{ std::numeric_limits<double>::infinity() };
  /** k: one step changes no length by more than a factor k anywhere (1/k <= sigma(I + delta G(x)) <= k). Gentle
   * steps keep the finite differences of the written grid close to the smooth map (measured: the strict test's failures
   * on swaps fell from hundreds to none between k = 10 and k = 2). */
  double MaximumStepDistortion{ 2.0 };
  /** A cell stops certifying stencils (they are then verified on the grid instead) when keeping them would shorten its
   * step below this fraction of what det J and the distortion allow. */
  double StencilStepFraction{ 0.5 };
  /** The first cells: this many along the domain's largest side (cubes as near as the box allows). */
  unsigned int InitialCellsPerAxis{ 12 };
  /** Refinement levels below the first cells. */
  unsigned int MaximumDepth{ 12 };
  /** Refinement stops (the bound stays valid, only looser) once this many cells exist. */
  std::size_t MaximumCells{ 500000 };

  /** Throws InputError naming the option outside its range. */
  void
  Validate() const;
};

/** \class CellCertificate
 * \brief Certifies a step over a whole box of the original space, not at points: det(I + delta G(x)) > 0 for every x
 * of the domain's current image, every difference stencil of spacing <= StencilSpacing keeps its orientation, and the
 * composite Jacobian's singular values stay in [1/K, K]. Documentation/Algorithm.md derives the bounds.
 *
 * Each cell (a box of the original space, dilated by the stencil reach: sqrt(2) h in 3-D, h in 2-D) carries a ball
 * B(y, rho) that holds its current image, a reference matrix R with ||J(x) - R|| <= beta over the cell, and products
 * s+ >= sigma_max(J), s- <= sigma_min(J). With G = G(y) of the far terms, mu = lambda_min((G + G^T)/2),
 * g = ||G||_2 and w the bound on ||G(x) - G||_2 over the ball, a step delta keeps
 * - det(I + delta G(x)) > 0 on the ball when 1 + delta (mu - w) > 0 (sigma_min(A) >= lambda_min of A's symmetric part),
 * - every difference stencil's orientation while sigma_min(R) > kappa beta (Q = R W + E with ||E||_F <= beta ||W||_F,
 *   kappa = ||W||_F / sigma_min(W) of the undeformed stencils), updated as R <- (I + delta G) R and
 *   beta <- (||I + delta G|| + delta w) beta + delta w ||R||,
 * - sigma_max(J) <= K and sigma_min(J) >= 1/K, from either bound.
 * Every condition is affine in the step along the path t delta, t in [0, 1], so holding at delta it holds on the
 * way.
 * Cells whose bound is loose against the bound at their centre are split (their children replay the steps taken so
 * far), so the solve's cost follows the landmarks and the cells, not the number of voxels.
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
class CellCertificate
{
public:
  using VectorT = VectorType<VDimension>;

  CellCertificate(const CellCertificateOptions & options, const VectorT & lower, const VectorT & upper);

  /** The largest delta (before any safety factor) the certificate allows for `interpolant`, the next step after those
   * of `map`. Cells are refined where that helps (up to `wanted`: no cell is split to allow more than it). The bounds
   * are kept for Advance. */
  double
  StepLengthBound(const RBFInterpolant<VDimension> & interpolant, const CompositeMap<VDimension> & map, double wanted);

  /** Moves every cell through the step of the last StepLengthBound with step length delta (<= that bound). */
  void
  Advance(double delta);

  CertificateSummary
  Summary() const;

  /** Which cells limited the last StepLengthBound, by reason (the Limiting* counts of the summary), without the pass
   * over every cell that Summary makes. */
  const CertificateSummary &
  GetLastLimits() const
  {
    return m_LastLimits;
  }

  /** True if `point` lies in the certified box. */
  bool
  Contains(const VectorT & point) const;

  std::size_t
  GetNumberOfCells() const
  {
    return m_Cells.size();
  }

private:
  using MatrixT = SquareMatrixType<VDimension>;
  struct Cell
  {
    VectorT Centre;
    VectorT HalfWidth;
    unsigned int Depth{ 0 };
    /** B(Position, Radius) holds the current image of the cell's ball (the box dilated by the stencil reach). */
    VectorT Position;
    double Radius{ 0.0 };
    double InitialRadius{ 0.0 };
    /** ||J(x) - Reference|| <= Deviation for every x of the ball: J's variation, for the stencils. */
    MatrixT Reference{ MatrixT::Identity() };
    double Deviation{ 0.0 };
    double ReferenceMinimum{ 1.0 };
    double ReferenceNorm{ 1.0 };
    /** Products of the per-step singular value bounds: valid at a cone point too. */
    double SingularUpper{ 1.0 };
    double SingularLower{ 1.0 };
    bool Cone{ false };
    /** The stencil condition was given up here (StencilStepFraction): stencils are not certified in this cell. */
    bool StencilsDropped{ false };
    bool Splittable{ true };

    double
    LowerSingularValue() const
    {
      return std::max(SingularLower, ReferenceMinimum - Deviation);
    }
    double
    UpperSingularValue() const
    {
      return std::min(SingularUpper, ReferenceNorm + Deviation);
    }
  };
  struct CellStep
  {
    BallGradientBound<VDimension> Bound;
    double Limit{ 0.0 };
    double PointLimit{ 0.0 };
    int Reason{ 0 };
    bool DropStencils{ false };
  };

  Cell
  MakeCell(const VectorT & centre, const VectorT & halfWidth, unsigned int depth) const;
  CellStep
  Evaluate(const Cell & cell, const RBFInterpolant<VDimension> & interpolant) const;
  static void
  Apply(Cell & cell, const BallGradientBound<VDimension> & bound, double delta, bool dropStencils = false);
  bool
  Certifies(const Cell & cell) const;
  bool
  CanSplit(const Cell & cell) const;

  CellCertificateOptions m_Options;
  VectorT m_Lower;
  VectorT m_Upper;
  double m_Dilation{ 0.0 };
  double m_Conditioning{ 1.0 };
  bool m_CertifyStencils{ false };
  double m_MinimumHalfWidth{ 0.0 };
  std::vector<Cell> m_Cells;
  std::vector<CellStep> m_Steps;
  std::size_t m_Refinements{ 0 };
  CertificateSummary m_LastLimits;
};

extern template class CellCertificate<2>;
extern template class CellCertificate<3>;

} // namespace foldfree

#include "ffCellCertificate.hxx"
