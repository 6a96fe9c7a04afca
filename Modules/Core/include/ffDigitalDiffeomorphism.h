#pragma once

#include "ffPointMatrix.h"

#include <array>
#include <functional>
#include <limits>

namespace foldfree
{

/** \class SampleGrid
 * \brief The samples form a regular grid in buffer order, row = i_0 + n_0 (i_1 + n_1 i_2) (ITK's), so that the
 * piecewise-linear map through the sample positions can be checked cell by cell.
 * \ingroup FoldFreeCore
 */
template <unsigned int VDimension>
struct SampleGrid
{
  std::array<Eigen::Index, VDimension> Size{};
  /** Sign of det(Direction * diag(Spacing)): a stencil is positive when its determinant has this sign. */
  double OrientationSign{ 1.0 };
};

/** Voxels of `grid` with a non-positive stencil determinant when the samples sit at positions + delta *
 * displacement (displacement may be null): the digital-diffeomorphism criterion of Liu et al. (IJCV 2024). In 3-D
 * the 8 corner stencils (forward/backward differences per axis) and the two central tetrahedra of the two
 * 5-tetrahedra decompositions of the voxel cubes (offsets (-1,-1,0), (-1,0,-1), (0,-1,-1) and (1,1,0), (0,1,1),
 * (1,0,1)); in 2-D the 4 corner stencils. Stencils that leave the grid are skipped. Counting stops at `limit`.
 * It is the same criterion itk::DisplacementFieldJacobianAnalysis applies to a displacement field. */
template <unsigned int VDimension>
Eigen::Index
CountDigitallyFoldedVoxels(const SampleGrid<VDimension> & grid,
                           const PointMatrixRef & positions,
                           const PointMatrixRef * displacement = nullptr,
                           double delta = 0.0,
                           Eigen::Index limit = std::numeric_limits<Eigen::Index>::max());

/** What DigitalDiffeomorphismStepLimiter did during one solve. */
struct DigitalDiffeomorphismStepStatistics
{
  /** Proposed steps halved because they would have folded a voxel. */
  unsigned int Halvings{ 0 };
  /** Steps taken at the smooth bound because no step down to the smallest fraction kept the grid unfolded. */
  unsigned int UnconstrainedSteps{ 0 };
  /** Digitally folded voxels after the last step (0 unless a step was unconstrained). */
  Eigen::Index FoldedVoxels{ 0 };
};

/** A FoldoverFreeDeformationOptions::StepLimiter that halves the proposed step until it folds no voxel of `grid`
 * that was not folded before, so that the piecewise-linear map through the output voxels (what a displacement
 * field file holds) stays a digital diffeomorphism, not only the smooth map at the voxel centres (which the step
 * length of Eq. 4.15 guarantees). The continuous bound does not cover the secant stencils: a cell can flip for
 * every step however short (seen on Colin27 at a landmark voxel with the biharmonic kernel, when two landmarks
 * swap). When halving reaches `smallestFraction` of the proposed step, the limiter takes the proposed step
 * (det J > 0 at the centres still holds) and counts it in `statistics`. */
template <unsigned int VDimension>
std::function<double(double, const PointMatrixRef &, const PointMatrixRef &)>
DigitalDiffeomorphismStepLimiter(const SampleGrid<VDimension> & grid,
                                 double smallestFraction = 1.0 / 64.0,
                                 DigitalDiffeomorphismStepStatistics * statistics = nullptr);

} // namespace foldfree
