#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <limits>

namespace foldfree
{

/** What a certified solve certifies, and how tightly (the map file's "certified domain"). */
struct CertificateSummary
{
  bool Enabled{ false };
  Eigen::VectorXd DomainLower{};
  Eigen::VectorXd DomainUpper{};
  double StencilSpacing{ 0.0 };
  double StencilAnisotropy{ 1.0 };
  double MaximumDistortion{ std::numeric_limits<double>::infinity() };
  /** Certified range of the composite Jacobian's singular values over the domain, cone cells excepted. */
  double SingularValueLower{ 1.0 };
  double SingularValueUpper{ 1.0 };
  /** The same over the cone cells (those holding a biharmonic centre; +inf / 0 when there are none). */
  double ConeSingularValueLower{ std::numeric_limits<double>::infinity() };
  double ConeSingularValueUpper{ 0.0 };
  /** Smallest certified margin (sigma_min(R) - kappa beta) / sigma_min(R) of the stencil condition over the cells that
   * certify stencils (> 0: every stencil keeps its orientation). */
  double StencilLower{ 1.0 };
  std::size_t Cells{ 0 };
  std::size_t Refinements{ 0 };
  unsigned int Depth{ 0 };
  /** Cells that hold a biharmonic centre: the cone point there keeps det J > 0 certified but not the stencils. */
  std::size_t ConeCells{ 0 };
  /** Cells that gave up the stencil condition (StencilStepFraction), and the share of the domain's volume whose
   * stencils stay certified (cone and given-up cells excluded). */
  std::size_t StencilDroppedCells{ 0 };
  double StencilCertifiedFraction{ 0.0 };
  /** Cells of the last step that limited the step length, by reason: continuum det J, stencils, distortion. */
  std::size_t LimitingContinuum{ 0 };
  std::size_t LimitingStencil{ 0 };
  std::size_t LimitingDistortion{ 0 };
};

} // namespace foldfree
