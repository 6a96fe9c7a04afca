#pragma once

#include "ffLaplacianDetailTransfer.h"
#include "ffMeshSmoothing.h"
#include "ffNormalizedCutPartition.h"
#include "ffPointMatrix.h"
#include "ffTriangleMeshTopology.h"

#include <map>
#include <string>

namespace foldfree
{

/** Which skin-sliding variant SkinSlide runs (thesis Ch. 6 Sec. 6.2). All variants share steps (1) partition and
 * (2) tangent-plane smoothing; they differ in step (3). */
enum class SkinSlidingMethod
{
  /** Ours (Sec. 6.2 "Graph Laplacian based skin sliding"): the detail xi = delta(M0) - delta(smoothed M0) (its
   * normal part by default, SkinSlidingOptions::NormalDetailOnly) is transferred onto the smoothed Md with Eq. 6.17
   * (rotation and scale, DetailTransfer::RotationAndScale) and the patch boundary as hard constraints (Eq. 6.16). */
  GraphLaplacian,
  /** The Yang et al. 2009 baseline as this project models it: the same detail added unchanged in the global axes
   * (DetailTransfer::LinearInterpolation), no reorientation or scaling. */
  LinearInterpolation,
  /** Tangent-plane smoothing only, no detail restoration: the result is the smoothed Md (the skin slid within Md's
   * surface and nothing else). */
  SmoothingOnly
};

/** Options of SkinSlide. */
struct SkinSlidingOptions
{
  /** Step (1): PartitionAndRefine. */
  PartitionOptions Partition{};
  /** Step (2): TangentPlaneSmoothing of every deformed patch of M0 and of Md. FixBoundary is forced to true (the
   * patch boundary must stay where it is). The default caps the sweeps at 10 (TangentPlaneSmoothing's own default is
   * 50; "much iteration may still degrade", Sec. 6.4.2) and turns the QualityGuard on: measured on CGAL's hand.off
   * bent by the foldover-free map (test SkinSliding.HandBentByFoldoverFreeMap), without the guard the smoothing
   * flipped 4 faces and the restored result had 2 flipped faces and a minimum angle of 1.06 degrees; with it, no flip
   * and 2.79 degrees (Md 2.27). */
  TangentPlaneSmoothingOptions Smoothing{ DefaultSmoothing() };

  static TangentPlaneSmoothingOptions
  DefaultSmoothing()
  {
    TangentPlaneSmoothingOptions smoothing;
    smoothing.MaximumIterations = 10;
    smoothing.QualityGuard = true;
    return smoothing;
  }
  /** true: every deformed region (label +1 or -1) is its own patch, smoothed with its own boundary fixed, so the
   * boundary between a stretch and a compression region stays fixed too. false: the union of all deformed faces is one
   * patch (the thesis' treatment of the "surface twist", where stretch and compression mix), only its boundary
   * against the undeformed faces (and the mesh boundary) is fixed. */
  bool SmoothRegionsSeparately{ true };
  /** Step (3)'s resampling mesh of Sec. 6.4.3: true, every disk-like patch of the smoothed Md is resampled where the
   * smoothed M0's vertices lie in the common unit-square embedding (EmbedPatchOnUnitSquare, LocatePoints,
   * ResamplePatch) before the detail is transferred onto it; false, vertex i of the smoothed Md is taken as the
   * partner of vertex i of the smoothed M0 (the identity correspondence the shared connectivity offers). Md's patch
   * is embedded with M0's boundary (EmbedPatchWithBoundary), so the two domains coincide on the boundary; a patch
   * whose ragged boundary fits no square goes onto the unit circle (SkinSlidingReport::CircleEmbeddedPatches);
   * patches with holes keep the identity. Off by default, measured on CGAL's hand.off bent by the foldover-free map
   * (SkinSliding.HandBentByFoldoverFreeMap): 3 of the 4 deformed patches resampled, 0 flipped faces, but a minimum
   * angle of 1.42 degrees and 1.65 % of the deformed faces under 15 degrees where the identity gives 2.79 and
   * 1.39 % (Md: 2.27 and 5.8 %): the mean-value maps of the two patches differ by the distortion the bend brought
   * ("this indeed risks a big distortion", Sec. 6.2), and with one connectivity the identity is the exact
   * correspondence. Through the holes' virtual fill (EmbedDisk) a band around a finger came out with 29 flipped
   * faces, so bands are not resampled. The embeddings are what make the transfer work when the connectivities
   * differ: TransferDetailBetweenPatches. */
  bool ResampleByEmbedding{ false };
  /** DetailTransferOptions::NormalDetailOnly for step (3) of GraphLaplacian: only the normal part of M0's detail over
   * its smoothed version is carried over. The smoothing is tangential, so the tangential part of that detail is M0's
   * own irregular spacing, and carrying it over undoes the smoothing. Measured on the bent hand: with it, the
   * minimum angle on the deformed faces went 2.27 -> 0.29 degrees; without it, 2.27 -> 3.06. LinearInterpolation
   * always adds the whole detail (it models Yang et al. 2009). */
  bool NormalDetailOnly{ true };
};

/** What SkinSlide measured. */
struct SkinSlidingReport
{
  /** Triangle quality of Md and of the result on the faces of the deformed regions (label != 0). Equal to the whole
   * mesh's when every face is deformed; both are left default when no face is deformed. */
  TriangleQuality Before{};
  TriangleQuality After{};
  /** (V(result) - V(Md)) / |V(Md)|, SignedVolume (meaningful for a closed, consistently oriented mesh). */
  double VolumeChange{ 0.0 };
  /** RMS over the patch-interior (moved) vertices of (d_res - d_0) / mean edge length of Md, with the normal detail
   * d_0 = (delta(M0) - delta(smoothed M0)) . n(smoothed M0) and d_res = (delta(result) - delta(smoothed Md)) .
   * n(smoothed Md), delta the uniform Laplacian (UniformLaplacian) and n the area-weighted vertex normals: how well
   * the result carries M0's normal detail over the smoothed Md (SmoothingOnly: d_res = 0, so this is the RMS detail
   * lost by the smoothing). 0 when no vertex moved. */
  double DetailError{ 0.0 };
  /** Mean and largest distance of the patch-interior vertices of the result to Md's surface (nearest point on the
   * faces incident to Md's 16 nearest vertices), divided by the mean edge length of Md. */
  double MeanSurfaceDistance{ 0.0 };
  double MaximumSurfaceDistance{ 0.0 };
  /** Patches resampled on the common unit square (SkinSlidingOptions::ResampleByEmbedding), and patches that kept the
   * identity correspondence: not disk-like (several boundary loops, e.g. a band around a finger, or a closed region),
   * fewer than four boundary vertices, an embedding that failed, the option off, or SmoothingOnly. */
  int ResampledPatches{ 0 };
  int IdentityPatches{ 0 };
  /** Of the resampled patches, those embedded on the unit circle instead of the square: no choice of four corners left
   * every interior edge off the square's sides (a ragged region boundary). */
  int CircleEmbeddedPatches{ 0 };
  /** Faces whose normal in the result has a non-positive dot product with their normal in Md. */
  int FlippedFaces{ 0 };
  /** Wall-clock seconds of "partition", "smoothing", "resampling", "detail" (step 3) and "total". */
  std::map<std::string, double> Seconds;
  /** Regions of the partition, and how many of them are deformed (label != 0). */
  int Regions{ 0 };
  int DeformedRegions{ 0 };
  /** Vertices moved by the pipeline (interior to a deformed patch) and faces of the deformed regions. */
  int MovedVertices{ 0 };
  int DeformedFaces{ 0 };
  /** The partition itself (regions and labels per face). */
  MeshPartition Partition{};
};

/** Skin sliding of Yu's thesis Ch. 6 Sec. 6.2 for a mesh pair M0 = `before`, Md = `after` with the same connectivity
 * `triangles`:
 *  (1) PartitionAndRefine(M0, Md) gives regions labelled stretch / compression / none;
 *  (2) every deformed patch (see SkinSlidingOptions::SmoothRegionsSeparately) of Md and, with the same patches, of M0
 *      is smoothed with TangentPlaneSmoothing, its boundary fixed: the vertices of Md slide within the tangent planes
 *      so the skinny triangles become well-shaped again;
 *  (3) the detail of M0 over its smoothed version is restored on the smoothed Md with TransferDetail (method: see
 *      SkinSlidingMethod) on the whole mesh, every vertex that is not interior to a deformed patch a hard
 *      constraint (ConstraintWeight = +infinity) at its Md position;
 *  (4) the faces outside the deformed patches and the patch boundaries are untouched (they are the hard
 *      constraints), which is the "embedding back" of the patches: the connectivity is shared, so nothing is cut or
 *      re-stitched.
 * With SkinSlidingOptions::ResampleByEmbedding, step (3) first builds the resampling mesh of Sec. 6.4.3 ("set up a
 * resampling mesh over the entire smoothed Md"): every disk-like patch of the smoothed M0 goes onto the unit square
 * (or circle), the smoothed Md's patch is embedded inside that boundary, and Md is sampled where M0's vertices lie;
 * the per-vertex affine maps of Eq. 6.17 are then taken between the smoothed M0 and that resampling mesh. Without it,
 * and for a patch that is not a disk (a band around a finger has two boundary loops), vertex i corresponds to vertex
 * i (SkinSlidingReport::IdentityPatches). The Laplacian is the uniform one (Eq. 6.5). When no vertex lies outside the
 * deformed patches (e.g. a closed mesh that is one deformed region), there is no boundary to constrain: step (3) then
 * uses soft constraints (ConstraintWeight 1, Eq. 6.16 as printed) towards the smoothed Md on every vertex. When no face
 * is deformed the result is Md. Throws InputError for different vertex counts, no triangles, an out-of-range or
 * repeated corner index, and whatever the components reject (degenerate faces, non-finite coordinates). */
PointMatrix<3>
SkinSlide(const PointMatrix<3> & before,
          const PointMatrix<3> & after,
          const TriangleMatrix & triangles,
          SkinSlidingMethod method,
          SkinSlidingReport & report,
          const SkinSlidingOptions & options = {});

} // namespace foldfree
