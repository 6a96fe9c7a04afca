#pragma once

#include "ffLaplacianDetailTransfer.h"
#include "ffPointMatrix.h"
#include "ffTriangleMeshTopology.h"

#include <array>
#include <limits>
#include <utility>
#include <vector>

namespace foldfree
{

/** Options of TransferDetailBetweenPatches. */
struct PatchDetailTransferOptions
{
  /** Eq. 6.15 or 6.17 (or the linear-interpolation baseline) for the transfer on the target's connectivity. */
  DetailTransfer Method{ DetailTransfer::RotationAndScale };
  /** Passed to TransferDetail; the target's boundary loop is the constraint set. Default: hard constraints. */
  DetailTransferOptions Transfer{ HardConstraints() };
  static DetailTransferOptions
  HardConstraints()
  {
    DetailTransferOptions options;
    options.ConstraintWeight = std::numeric_limits<double>::infinity();
    return options;
  }
};

/** What TransferDetailBetweenPatches did with the positional constraints. */
struct PatchDetailTransferReport
{
  /** Largest |uv - target| of the landmark constraints after the source embedding was deformed (0 without landmarks).
   */
  double LandmarkResidual{ 0.0 };
  /** Triangles of the deformed source embedding with non-positive area (0: foldover-free). */
  Eigen::Index FlippedTriangles{ 0 };
  /** Iterations of the foldover-free iteration (0 without landmarks). */
  std::size_t Iterations{ 0 };
};

/** Detail transfer between ROI patches of different connectivity (thesis Sec. 6.4.3, Fig. 6-5 and 6-8): the detail of
 * `sourceDetailed` over `sourceBase` (one connectivity, `sourceTriangles`) is carried onto `targetBase`
 * (`targetTriangles`), and the detailed target is returned on the target's vertices.
 * 1. Both patches go onto the unit square (EmbedPatchOnUnitSquare) with their `corners` (the same corner order).
 * 2. Landmarks (pairs of source vertex, target vertex) are the "positional constraints ... to deform the 2D embeddings
 *    to match them": the source embedding is deformed with the texture-mapping module's foldover-free
 *    reparameterization (ReparameterizeWithConstraints, no subdivision) so that each landmark source vertex lands on
 *    its target vertex's place, every source boundary vertex held where it is.
 * 3. Every target vertex is located in the (deformed) source embedding and the source's detailed and base positions
 *    are interpolated there (ResamplePatch): the source on the target's connectivity.
 * 4. TransferDetail from those onto `targetBase`, the target's boundary loop constrained.
 * Throws InputError for patches that EmbedPatchOnUnitSquare rejects, mismatched row counts, landmark indices out of
 * range, repeated or on the boundary, a landmark solve that does not converge or folds the embedding, and what the
 * components reject. */
PointMatrix<3>
TransferDetailBetweenPatches(const PointMatrix<3> & sourceDetailed,
                             const PointMatrix<3> & sourceBase,
                             const TriangleMatrix & sourceTriangles,
                             const std::array<int, 4> & sourceCorners,
                             const PointMatrix<3> & targetBase,
                             const TriangleMatrix & targetTriangles,
                             const std::array<int, 4> & targetCorners,
                             const std::vector<std::pair<int, int>> & landmarks,
                             PatchDetailTransferReport & report,
                             const PatchDetailTransferOptions & options = {});

} // namespace foldfree
