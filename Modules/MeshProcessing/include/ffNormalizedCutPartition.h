#pragma once

#include "ffPointMatrix.h"
#include "ffTriangleMeshTopology.h"

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace foldfree
{

/** Options of PartitionDeformedMesh (thesis Sec. 6.3). */
struct PartitionOptions
{
  /** t: the number of non-trivial eigenvectors spanning the embedding. The thesis uses the 2nd, 3rd and 4th smallest
   * (Fig. 6-2), so t = 3 and the constant first eigenvector (eigenvalue 0) is dropped. For a region with fewer than
   * t + 2 faces t is reduced to (faces - 2). Must be >= 1. */
  int EigenvectorCount{ 3 };
  /** The terminating criterion of Sec. 6.3: a region is bipartitioned while the ratio of the smallest to the largest
   * singular value of the covariance of its embedding rows is below this (0.25 in the thesis). In (0, 1]. */
  double StopRatio{ 0.25 };
  /** Regions are only bipartitioned when they have at least 2 * MinimumRegionFaces faces, and after the recursion
   * every region smaller than this ("fragment") is merged into its most-connected neighbour. Must be >= 1. */
  int MinimumRegionFaces{ 20 };
  /** epsilon: a region is stretched when its mean det(A_i) exceeds 1 + epsilon, compressed below 1 - epsilon, and
   * not deformed otherwise. In [0, 1). */
  double NoDeformationBand{ 0.05 };
  /** After the fragments are merged, adjacent regions with the same label are joined (step 4'), so that the
   * partition has one region per connected stretch, compression or no-deformation part and the boundary refinement
   * only moves boundaries between different labels. Off: the regions of the recursive bipartition are kept. */
  bool MergeSameLabelRegions{ true };
  /** Seeds the random restarts of the 2-means clustering (the first start is deterministic farthest-point seeding). */
  unsigned Seed{ 1 };
  /** PartitionAndRefine only: the dual rings of the band around each boundary handed to RefineRegionBoundary (the
   * thesis uses 4). Must be >= 1. */
  int RefinementRings{ 4 };
};

/** What PartitionAndRefine did to the boundary of one pair of regions adjacent after the normalized cut. Region ids
 * are those of the final partition (the refinement never removes a region, so they correspond one to one to the
 * normalized-cut regions). Lengths are 3-D lengths on the mesh `before` (RegionBoundaryLength), edges are mesh edges
 * (RegionBoundaryEdgeCount); "before" is measured on the normalized-cut partition, "after" on the final one, so
 * the after values also reflect the refinement of the other pairs sharing a region. */
struct RegionPairRefinement
{
  int A{ 0 };
  int B{ 0 };
  double LengthBefore{ 0.0 };
  double LengthAfter{ 0.0 };
  int EdgesBefore{ 0 };
  int EdgesAfter{ 0 };
  /** False when no cut was applied to this pair: the regions no longer shared an edge by their turn (the refinement
   * of an earlier pair moved it), or the minimum cut would have given every face of A or of B to the other region
   * (a region lying entirely inside the band, without faces outside it to tie it to its side) and was rejected. */
  bool Applied{ true };
};

/** The result of PartitionDeformedMesh; every vector has one entry per face (row of the triangle matrix). */
struct MeshPartition
{
  /** Region of each face, 0 .. Regions - 1, numbered in the order of their first face. */
  Eigen::VectorXi Region;
  /** +1 stretch, -1 compression, 0 no deformation: the label of the face's region, from the region's mean Attribute
   * (unweighted mean over its faces) against 1 -/+ NoDeformationBand. */
  Eigen::VectorXi Label;
  /** det(A_i) of TriangleDeformationGradient: the Sumner-Popovic prism volume ratio Vol_d / Vol_0, which equals
   * (deformed area / rest area)^(3/2). */
  Eigen::VectorXd Attribute;
  int Regions{ 0 };
  /** PartitionAndRefine only (empty otherwise): one entry per pair of regions adjacent after the normalized cut, in
   * the order refined (ascending normalized-cut ids). */
  std::vector<RegionPairRefinement> Refinements;
};

/** The edges of the dual graph of Sec. 6.3: every unordered pair (i, j), i < j, of faces that share a mesh edge (an
 * edge used by more than two faces joins every pair of them), sorted, each pair once. Throws InputError for a negative
 * vertex index. */
std::vector<std::pair<int, int>>
FaceAdjacency(const TriangleMatrix & triangles);

/** The normalized-cut partition of a deformed mesh pair (thesis Sec. 6.3, partition steps 1-4; the min-cut boundary
 * refinement of step 5 is PartitionAndRefine).
 *
 * 1. Attribute a_i = det(A_i), A_i the affine map between the Sumner-Popovic tetrahedra of face i before and after.
 * 2. Dual graph weights w_ij = exp(-(a_i - a_j)^2 / sigma^2) on adjacent faces (Eq. 6.1), with sigma the standard
 *    deviation of |a_i - a_j| over the adjacent pairs (PairwiseDistanceDeviation), computed once on the whole mesh.
 *    When that deviation is 0 (all adjacent distances equal), sigma is their common value, or 1 if that is 0 too
 *    (then every weight is 1). Weights below 1e-12 (the largest possible weight is 1) are treated as cut edges: they
 *    would make D nearly singular, and they only ever join faces whose attributes differ by > 5 sigma.
 * 3. The regions start as the connected components of that graph. A region is recursively bipartitioned: on its own
 *    subgraph (recomputed at each level), the t + 1 smallest pairs of L x = lambda D x (L = D - W, Eq. 6.2) are
 *    computed and the constant first one dropped. The embedding rows are y_f = (x_k(f) / sqrt(lambda_k))_k (the
 *    commute-time scaling). The D-orthonormal eigenvectors themselves have a covariance close to I / sum(d) whatever
 *    the graph (X^T D X = I), so their singular-value ratio would carry no information; with this scaling the
 *    covariance's singular values behave like lambda_2 / lambda_k: a region made of weakly joined parts has
 *    lambda_2 near 0 and a ratio near 0, while a compact homogeneous region (lambda_2..lambda_4 of one order) keeps
 *    a ratio above 0.25 and is not split. (A long homogeneous, path-like region, lambda_k ~ (k - 1)^2, gives 1/9 and
 *    is split: over-segmentation of uniform regions is possible; it does not change their labels.)
 *    The region is split when it has >= 2 MinimumRegionFaces faces and either the ratio is below StopRatio or it is
 *    mixed: at least MinimumRegionFaces faces with a_i > 1 + NoDeformationBand and as many with a_i < 1 -
 *    NoDeformationBand. (A smooth bend changes a_i little between neighbours, so the Eq. 6.1 weights barely shape the
 *    graph and the ratio alone left the whole bent hand as one region in 8 of 16 bends, agreement down to 0; with the
 *    mixed rule every one of them labels >= 79 % of the clearly deformed faces right; test
 *    NormalizedCut.HandBendsOfSeveralShapes.) The split: 2-means on the embedding rows (best of a farthest-point start
 *    and 4 seeded random starts, by within-cluster sum of squares). When 2-means peels off a side smaller than
 *    MinimumRegionFaces (a few weakly attached faces lying far out in the embedding), the split is instead the
 *    threshold on the first embedding coordinate minimizing Ncut (Eq. 6.3) among those leaving both sides >=
 *    MinimumRegionFaces faces. Each side is then further split into its connected pieces so that every subgraph stays
 *    connected. A region whose eigensolver does not converge is kept whole.
 * 4. Fragments (< MinimumRegionFaces faces), smallest first, are merged into the neighbour region with the largest
 *    summed weight across their common edges (ties: more shared edges, then the lower region); a fragment without
 *    neighbours (a small connected component of the mesh) stays. Then (MergeSameLabelRegions) adjacent regions with
 *    the same label are joined.
 *
 * Throws InputError for: different vertex counts of `before` and `after`, no triangles, an index outside the vertex
 * range, a non-finite coordinate of a used vertex, a face degenerate before or after (|e1 x e2| <= 1e-12 |e1| |e2|),
 * invalid options. The caller must make sure both meshes share `triangles` (same connectivity). */
MeshPartition
PartitionDeformedMesh(const PointMatrix<3> & before,
                      const PointMatrix<3> & after,
                      const TriangleMatrix & triangles,
                      const PartitionOptions & options = {});

/** The partition pipeline of thesis Sec. 6.3, steps 1-5: PartitionDeformedMesh, then the boundary of every pair of
 * regions adjacent in its result is refined with RefineRegionBoundary (Boykov-Kolmogorov min cut, Eq. 6.4
 * capacities, options.RefinementRings rings, edge lengths of `before`, and the sigma of Eq. 6.1 computed by the
 * partition on the whole mesh, so that Eq. 6.4 is Eq. 6.1's weight times the edge length).
 * Pairs are refined one after the other in ascending order of (a, b), each on the labelling left by the previous
 * ones; a pair no longer adjacent by then is skipped, and a cut that would empty one of the two regions is rejected
 * (both reported with RegionPairRefinement::Applied false). No region disappears, but one may become
 * disconnected. Afterwards the regions are renumbered in the order of their first face and every Label is re-derived
 * from the final region's mean Attribute, as in PartitionDeformedMesh. Throws InputError like PartitionDeformedMesh,
 * and for RefinementRings < 1. */
MeshPartition
PartitionAndRefine(const PointMatrix<3> & before,
                   const PointMatrix<3> & after,
                   const TriangleMatrix & triangles,
                   const PartitionOptions & options = {});

} // namespace foldfree
