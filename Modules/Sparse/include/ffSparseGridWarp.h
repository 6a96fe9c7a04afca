#pragma once

#include "ffFoldoverFreeDeformation.h"
#include "ffVDBFile.h"

#include <functional>
#include <string>

namespace foldfree
{

/** How a warped voxel takes its value from the input grid (index space). */
enum class SparseInterpolation
{
  /** The nearest input voxel (label grids). */
  Nearest,
  /** Trilinear in double precision over the 8 surrounding voxels, as ITK's LinearInterpolateImageFunction. */
  Linear,
  /** OpenVDB's QuadraticSampler (its highest-order one; float and double grids only). */
  Quadratic
};

/** Options of WarpSparseGrid. */
struct SparseWarpOptions
{
  /** The Core iteration; a Tolerance <= 0 means 1e-3 of the smallest voxel size. */
  FoldoverFreeDeformationOptions Deformation{};
  SparseInterpolation Interpolation{ SparseInterpolation::Linear };
  /** Voxels added around the estimated output region on top of the estimate's own stretch (index units). */
  int MarginVoxels{ 1 };
  /** Rounds of "solve, check the region is closed, grow it" before giving up (each round re-solves). */
  unsigned int MaximumRegionRounds{ 4 };
  /** Renormalize a warped narrow-band level set into a signed distance with the input's band width (OpenVDB's
   * LevelSetTracker: the Eikonal equation iterated in the band); off keeps the warped values (no longer distances
   * where the map stretches). */
  bool RenormalizeLevelSet{ true };
  /** Also build the displacement T(x) - x (world units) as a Vec3f grid on the output's active voxels. */
  bool ComputeDisplacement{ false };
  /** Optional: a line of text at each stage (region estimate, each round). */
  std::function<void(const std::string &)> Log{};
};

/** Everything WarpSparseGrid produced and measured. */
struct SparseWarpResult
{
  /** The warped grid: the input's type, name, class, metadata and transform. */
  openvdb::GridBase::Ptr Output;
  /** det dT/dx at every active voxel of Output (FloatGrid "jacobian_determinant"; inactive voxels are not evaluated and
   * hold the background 0). */
  openvdb::FloatGrid::Ptr JacobianDeterminant;
  /** T(x) - x in world units at every active voxel of Output (when asked for). */
  openvdb::Vec3fGrid::Ptr Displacement;
  /** The map of the final round: T goes from output world points to input world points. */
  CompositeMap<3> Map;
  std::vector<IterationRecord> Iterations;
  bool Converged{ false };
  double Residual{ 0.0 };
  double Tolerance{ 0.0 };
  std::string StopReason;
  /** det J over the voxels the step length was checked at (the candidates, a superset of Output's active voxels). */
  double MinimumJacobianDeterminant{ 1.0 };
  double MaximumJacobianDeterminant{ 1.0 };
  /** Active output voxels whose accumulated det J is not positive and finite (0 by construction). */
  std::size_t FoldedVoxels{ 0 };
  std::size_t InputActiveVoxels{ 0 };
  /** The voxels the final round solved on (Eq. 4.15 samples): Output's active voxels and a closing layer. */
  std::size_t CandidateVoxels{ 0 };
  std::size_t OutputActiveVoxels{ 0 };
  /** Voxels of the output's active bounding box: what a dense warp of the same region would have to solve on. */
  std::size_t BoundingBoxVoxels{ 0 };
  unsigned int RegionRounds{ 0 };
  /** Output voxels that the last round still found outside its candidates (0 when the region closed). */
  std::size_t UncoveredVoxels{ 0 };
  bool LevelSetRenormalized{ false };
  double EstimateSeconds{ 0.0 };
  double SolveSeconds{ 0.0 };
  /** Resampling, level-set renormalization included (RenormalizeSeconds of it), and the det J / displacement grids. */
  double ResampleSeconds{ 0.0 };
  double RenormalizeSeconds{ 0.0 };
};

/** \brief Warps a sparse OpenVDB grid with the foldover-free map (thesis Sec. 4.2) at a cost proportional to the
 * active voxels, not to the bounding box.
 *
 * ITK's convention: T takes output points to input points, T(fixed_k) = moving_k, output(x) = input(T(x)); the
 * output grid has the input's transform. The output's active region is T^-1 of the input's: it is estimated by
 * mapping the corners of every input leaf node through the opposite foldover-free map S (moving -> fixed, solved
 * at those corners only), interpolating inside each leaf and dilating by the estimate's stretch plus a margin.
 * The Core iteration then runs with the candidate voxels as its samples, so det J > 0 holds at every one of them.
 * An output voxel is active when its sample touches an active input voxel (linear: a stencil voxel of weight
 * above 1e-6); for level sets, when its whole stencil lies in the band (inactive voxels hold +-background, not
 * distances).
 * The region is accepted when every active output voxel's 26 neighbours are candidates and one active voxel of every
 * input leaf pulled back by the exact inverse of T lands on a candidate; otherwise the missing voxels are added and
 * the iteration re-solved (MaximumRegionRounds). Supports FloatGrid, DoubleGrid and Int32Grid (labels).
 * @param[in] input   the grid to warp
 * @param[in] fixed   #C by 3 landmarks of the output space (world coordinates of the grid, LPS mm for ITK grids)
 * @param[in] moving  #C by 3 where each must map to in the input
 * Throws InputError for an unsupported grid type, a non-affine transform, a grid without active voxels, landmarks
 * far outside the grid's active region, or invalid options.
 */
SparseWarpResult
WarpSparseGrid(const openvdb::GridBase & input,
               const PointMatrix<3> & fixed,
               const PointMatrix<3> & moving,
               const SparseWarpOptions & options = {});

} // namespace foldfree
