#pragma once

#include "ffDiskEmbedding.h"
#include "ffFoldoverFreeDeformation.h"

#include <vector>

namespace foldfree
{

/** \class TriangleInversionStepLimiter
 * \brief The per-triangle check of DESIGN.md ("Meshes") in 2-D: det(I + delta G) > 0 at every vertex does not keep a
 * piecewise-linear triangle from flipping, so after each proposed step every triangle's signed area is checked and
 * delta halved while one is non-positive. When the triangles hold the accepted delta below SubdivisionThreshold it
 * records the ones that flip under the proposed step (the motion Sec. 3.3 (1) predicts), for the Steiner-vertex
 * subdivision; every step renews the record. Plugs into FoldoverFreeDeformationOptions::StepLimiter.
 * \ingroup FoldFreeParameterization
 */
class TriangleInversionStepLimiter
{
public:
  /** `triangles` must outlive the limiter. */
  TriangleInversionStepLimiter(const TriangleMatrix & triangles, double subdivisionThreshold);

  double
  operator()(double proposed, const PointMatrixRef & positions, const PointMatrixRef & displacements);

  bool
  NeedsSubdivision() const
  {
    return !LimitingTriangles.empty();
  }

  std::size_t Steps{ 0 };
  std::size_t Halvings{ 0 };
  /** The triangles that held the latest step below SubdivisionThreshold (empty if it was not held there). */
  std::vector<Eigen::Index> LimitingTriangles;

private:
  std::vector<Eigen::Index>
  Flipped(double delta, const PointMatrixRef & positions, const PointMatrixRef & displacements) const;

  const TriangleMatrix & m_Triangles;
  double m_SubdivisionThreshold;
};

/** Options of ReparameterizeWithConstraints; defaults follow the thesis (TPS kernel, [0, 1]^2 domain). */
struct ReparameterizationOptions
{
  ReparameterizationOptions()
  {
    Deformation.Kernel = RadialKernel{ KernelType::ThinPlateSpline, 0.0 };
    Deformation.Tolerance = 1e-4;
    Deformation.MaximumIterations = 500;
  }

  /** The Core iteration: the thesis' thin-plate spline r^2 log r, Tolerance 1e-4 in uv units, 500 iterations. */
  FoldoverFreeDeformationOptions Deformation{};
  /** Add Steiner vertices where the triangle check holds delta below SubdivisionThreshold (Sec. 3.3). */
  bool Subdivide{ true };
  /** delta_threshold of Sec. 3.3. */
  double SubdivisionThreshold{ 1e-2 };
  unsigned int MaximumSubdivisionRounds{ 100 };
  /** A subdivision round that needs more Steiner vertices than this is abandoned (the iteration stops there). */
  Eigen::Index MaximumAddedVerticesPerRound{ 20000 };
};

/** The re-parameterized mesh: input vertices first and in order, Steiner vertices appended (virtual hole centres
 * dropped), with the numbers the report gives. */
struct ReparameterizationResult
{
  PointMatrix<3> Vertices;
  PointMatrix<2> UV;
  TriangleMatrix Triangles;
  Eigen::Index AddedVertices{ 0 };
  unsigned int SubdivisionRounds{ 0 };
  std::vector<IterationRecord> Iterations;
  bool Converged{ false };
  /** max over the constraints of |uv - target|. */
  double Residual{ 0.0 };
  std::string StopReason;
  /** Triangles (virtual fills included in the check, counted here: real ones only) with non-positive uv area. */
  Eigen::Index FlippedTriangles{ 0 };
  std::size_t StepHalvings{ 0 };
  unsigned int ReroutedPairs{ 0 };
  /** Outer-boundary vertices held in place because the constraints alone do not span the plane (fewer than three, or
   * all on one line): 0 or 3. */
  Eigen::Index AnchoredBoundaryVertices{ 0 };
};

/** Sec. 3.1.2: moves `constraints` (vertex indices of the input mesh) of `embedding` onto `targets` (#C by 2 uv) with
 * the Core foldover-free iteration (N = 2) on every vertex, virtual hole centres included, and a free boundary; the
 * triangle check keeps every triangle (virtual fills too, so holes cannot cross themselves) from flipping. Where the
 * triangles hold the step below SubdivisionThreshold the solve ends there, the triangles that flipped under the
 * proposed step are bisected (Rivara's longest-edge bisection in the initial embedding) with each Steiner vertex placed
 * where the smooth map built so far takes it, and a new solve goes on from there (Sec. 3.3). Crossing constraint
 * paths are rerouted (the Core's form of Sec. 3.4.4's displacement rotation). Constraints that do not span the plane
 * (fewer than three, or within 5 % of one line) leave the RBF's affine part undetermined; three outer-boundary vertices
 * are then held where the embedding put them (AnchoredBoundaryVertices). Throws InputError for constraint indices out
 * of range or repeated, non-finite targets, and what the Core refuses. */
ReparameterizationResult
ReparameterizeWithConstraints(const DiskEmbedding & embedding,
                              const std::vector<int> & constraints,
                              const PointMatrix<2> & targets,
                              const ReparameterizationOptions & options = {});

/** A baseline's uv and its flipped (non-positive area) input triangles. */
struct BaselineParameterization
{
  PointMatrix<2> UV;
  Eigen::Index FlippedTriangles{ 0 };
  double Residual{ 0.0 };
};

/** Tang et al. 2003: one RBF (thin-plate spline) fitted to the constraints' displacements, applied to every vertex
 * (with the same boundary anchors as ReparameterizeWithConstraints when the constraints do not span the plane). */
BaselineParameterization
OneShotRBFReparameterization(const DiskEmbedding & embedding,
                             const std::vector<int> & constraints,
                             const PointMatrix<2> & targets,
                             const RadialKernel & kernel = RadialKernel{ KernelType::ThinPlateSpline, 0.0 });

/** The harmonic map (cotangent weights, CHOLMOD) with the outer boundary fixed where the embedding put it and the
 * constraint vertices fixed at their targets (Fig. 3-1d). */
BaselineParameterization
ConstrainedHarmonicMap(const DiskEmbedding & embedding,
                       const std::vector<int> & constraints,
                       const PointMatrix<2> & targets);

/** Checks constraint indices (in range of the input mesh, distinct, not on a virtual vertex) and targets (finite, #C
 * rows). Throws InputError beginning with `context`. */
void
ValidateTextureConstraints(const DiskEmbedding & embedding,
                           const std::vector<int> & constraints,
                           const PointMatrix<2> & targets,
                           const std::string & context);

} // namespace foldfree
