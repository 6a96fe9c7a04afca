#pragma once

// What `foldfree partition`, `smooth` and `skinslide` compute, callable without the command line: the mesh pair
// M0 / Md (read, or made by the Core map of landmarks), its partition, the smoothing of one mesh and skin sliding,
// each with a result that serialises itself (ToJSON) for the report.
#include "ffMeshSmoothing.h"
#include "ffNormalizedCutPartition.h"
#include "ffSkinSliding.h"
#include "ffTriangleSurface.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace foldfree
{

/** The report record of a TriangleQuality: min_angle_degrees, share_below_15_degrees, mean_aspect_ratio,
 * max_aspect_ratio. */
nlohmann::json
ToJSON(const TriangleQuality & quality);

/** Where the mesh pair comes from: M0, and Md from a file with the same connectivity or from a landmark pair CSV. */
struct MeshPairFiles
{
  std::string Before;
  std::string After;
  std::string Landmarks;
};

/** How Md was made from --landmarks. */
struct MeshPairDeformation
{
  std::string LandmarkFile;
  Eigen::Index Landmarks{ 0 };
  std::size_t Iterations{ 0 };
  double Residual{ 0.0 };
  double MinimumVertexDeterminant{ 1.0 };
  unsigned int ReroutedPairs{ 0 };

  /** landmark_file, landmarks, iteration_count, max_residual, min_det_j_vertices, rerouted_pairs. */
  nlohmann::json
  ToJSON() const;
};

/** \class MeshPair
 * \brief M0 and Md: the same triangles, the vertices before and after the deformation.
 * \ingroup FoldFreeMeshProcessing
 */
struct MeshPair
{
  TriangleSurface Before;
  /** Md: the vertices of the after file, or M0's vertices moved by the Core map; M0's triangles. */
  TriangleSurface After;
  std::size_t BoundaryLoops{ 0 };
  /** Only when Md was made from landmarks. */
  std::optional<MeshPairDeformation> Deformation;
};

/** Reads M0, and Md from `files.After` (same vertex count and the same triangles in the same order) or from
 * `files.Landmarks` (the Core's DeformFoldoverFree of M0's vertices, which must converge). Throws InputError naming
 * the file and its option (--before, --after, --landmarks): exactly one of After and Landmarks must be given;
 * different connectivity; a landmark file the Core cannot reach without folding; and what ReadSurface and
 * BoundaryLoops refuse (non-manifold edges, inconsistent orientation). */
MeshPair
ReadMeshPair(const MeshPairFiles & files);

/** \class MeshPairPartition
 * \brief The stretch / compression / undeformed regions of a mesh pair (thesis Sec. 6.3) and their summary.
 * \ingroup FoldFreeMeshProcessing
 */
struct MeshPairPartition
{
  PartitionOptions Options;
  MeshPartition Partition;
  int StretchFaces{ 0 };
  int CompressionFaces{ 0 };
  int UndeformedFaces{ 0 };
  double Seconds{ 0.0 };

  /** M0 with the cell arrays Region, Label (+1 stretch, -1 compression, 0 none) and DetA. */
  TriangleSurface
  LabelledSurface(const TriangleSurface & before) const;

  /** regions, stretch_faces, compression_faces, undeformed_faces, min_det_a, max_det_a, options, region_records
   * (region, faces, label, mean_det_a), refinements (a, b, applied, length/edges before and after). */
  nlohmann::json
  ToJSON() const;
};

MeshPairPartition
PartitionMeshPair(const MeshPair & pair, const PartitionOptions & options);

/** Settings of SmoothTriangleMesh; unset values take the method's defaults. */
struct TriangleMeshSmoothingSettings
{
  /** Tangent-plane smoothing (Sec. 6.4.2), else the implicit mean-curvature flow. */
  bool Tangent{ true };
  /** tangent: maximum Gauss-Seidel sweeps; curvature flow: implicit steps. */
  std::optional<int> Iterations;
  std::optional<double> StepLength;
  /** tangent only. */
  bool QualityGuard{ false };
};

/** \class TriangleMeshSmoothing
 * \brief The smoothed vertices and what the smoothing did to the triangles, the volume and the surface.
 * \ingroup FoldFreeMeshProcessing
 */
struct TriangleMeshSmoothing
{
  std::string Method;
  SmoothingResult Smoothing;
  double StepLength{ 0.0 };
  int IterationLimit{ 0 };
  bool QualityGuard{ false };
  TriangleQuality Before;
  TriangleQuality After;
  double VolumeBefore{ 0.0 };
  double VolumeAfter{ 0.0 };
  /** (after - before) / |before|; 0 for an open mesh of zero volume. */
  double VolumeChange{ 0.0 };
  double MeanNormalMovement{ 0.0 };
  double Seconds{ 0.0 };

  /** method, lambda, iteration_limit, iteration_count, quality_guard, last_relative_move, quality_before,
   * quality_after, volume_before, volume_after, volume_change, mean_normal_movement. */
  nlohmann::json
  ToJSON() const;
};

TriangleMeshSmoothing
SmoothTriangleMesh(const PointMatrix<3> & vertices,
                   const TriangleMatrix & triangles,
                   const TriangleMeshSmoothingSettings & settings);

/** \class MeshPairSkinSliding
 * \brief The result of skin sliding a mesh pair (thesis Ch. 6 Sec. 6.2) and its report.
 * \ingroup FoldFreeMeshProcessing
 */
struct MeshPairSkinSliding
{
  SkinSlidingMethod Method{ SkinSlidingMethod::GraphLaplacian };
  SkinSlidingOptions Options;
  PointMatrix<3> Positions;
  SkinSlidingReport Report;

  /** The result mesh with the cell arrays Region and Label of the partition. */
  TriangleSurface
  SlidSurface(const TriangleMatrix & triangles) const;

  /** method, smoothing_iterations, regions_separately, resample, normal_detail_only, the patch counts, regions,
   * deformed_regions, deformed_faces, moved_vertices, quality_before, quality_after (of the deformed faces),
   * detail_error, volume_change, mean/max_surface_distance, flipped_faces. The step timings are in Report.Seconds. */
  nlohmann::json
  ToJSON() const;
};

MeshPairSkinSliding
SkinSlideMeshPair(const MeshPair & pair, SkinSlidingMethod method, const SkinSlidingOptions & options);

} // namespace foldfree
