#include "ffPatchDetailTransfer.h"

#include "ffConstrainedReparameterization.h"
#include "ffDiskEmbedding.h"
#include "ffInputError.h"
#include "ffPatchResampling.h"

#include <set>
#include <string>

namespace foldfree
{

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
                             const PatchDetailTransferOptions & options)
{
  const std::string context = "TransferDetailBetweenPatches";
  report = PatchDetailTransferReport{};
  if (sourceDetailed.rows() != sourceBase.rows())
  {
    throw InputError(context + ": the source's detailed and base positions have " +
                     std::to_string(sourceDetailed.rows()) + " and " + std::to_string(sourceBase.rows()) +
                     " rows; they must share one connectivity");
  }
  PointMatrix<2> sourceUV = EmbedPatchOnUnitSquare(sourceBase, sourceTriangles, sourceCorners);
  const PointMatrix<2> targetUV = EmbedPatchOnUnitSquare(targetBase, targetTriangles, targetCorners);
  const std::vector<std::vector<int>> sourceLoops = ValidateDiskLikeMesh(sourceBase, sourceTriangles, context);
  const std::vector<std::vector<int>> targetLoops = ValidateDiskLikeMesh(targetBase, targetTriangles, context);

  if (!landmarks.empty())
  {
    const std::set<int> sourceBoundary(sourceLoops.front().begin(), sourceLoops.front().end());
    std::set<int> seen;
    std::vector<int> constraints(sourceLoops.front().begin(), sourceLoops.front().end());
    PointMatrix<2> targets(Eigen::Index(constraints.size() + landmarks.size()), 2);
    for (std::size_t k = 0; k < constraints.size(); ++k)
    {
      targets.row(Eigen::Index(k)) = sourceUV.row(constraints[k]);
    }
    for (std::size_t k = 0; k < landmarks.size(); ++k)
    {
      const auto [s, t] = landmarks[k];
      const std::string name = context + ": landmark " + std::to_string(k);
      if (s < 0 || s >= sourceBase.rows() || t < 0 || t >= targetBase.rows())
      {
        throw InputError(name + " (" + std::to_string(s) + ", " + std::to_string(t) + ") is out of range");
      }
      if (sourceBoundary.count(s) != 0)
      {
        throw InputError(name + ": source vertex " + std::to_string(s) + " lies on the boundary, which is held");
      }
      if (!seen.insert(s).second)
      {
        throw InputError(name + ": source vertex " + std::to_string(s) + " is used twice");
      }
      constraints.push_back(s);
      targets.row(Eigen::Index(constraints.size() - 1)) = targetUV.row(t);
    }
    DiskEmbedding embedding;
    embedding.Vertices = sourceBase;
    embedding.UV = sourceUV;
    embedding.Triangles = sourceTriangles;
    embedding.InputVertices = sourceBase.rows();
    embedding.InputTriangles = sourceTriangles.rows();
    embedding.Loops = sourceLoops;
    ReparameterizationOptions reparameterization;
    // Subdivision would add source vertices without a detailed position; the source keeps its connectivity.
    reparameterization.Subdivide = false;
    const ReparameterizationResult moved =
      ReparameterizeWithConstraints(embedding, constraints, targets, reparameterization);
    report.LandmarkResidual = moved.Residual;
    report.FlippedTriangles = moved.FlippedTriangles;
    report.Iterations = moved.Iterations.size();
    if (!moved.Converged || moved.FlippedTriangles > 0)
    {
      throw InputError(context + ": the source embedding could not be deformed onto the landmarks without folding (" +
                       moved.StopReason + ", residual " + std::to_string(moved.Residual) + ")");
    }
    sourceUV = moved.UV.topRows(sourceBase.rows());
  }

  const PointMatrix<3> detailed = ResamplePatch(sourceDetailed, sourceUV, sourceTriangles, targetUV);
  const PointMatrix<3> base = ResamplePatch(sourceBase, sourceUV, sourceTriangles, targetUV);
  return TransferDetail(
    detailed, base, targetBase, targetTriangles, targetLoops.front(), options.Method, options.Transfer);
}

} // namespace foldfree
