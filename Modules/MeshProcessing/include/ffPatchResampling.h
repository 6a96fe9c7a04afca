#pragma once

#include "ffPointMatrix.h"
#include "ffTriangleMeshTopology.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace foldfree
{

/** Resampling of matched ROI patches, thesis Sec. 6.4.3 (first half): both patches are embedded into a common 2-D
 * domain, the unit square, with corresponding boundary corners; a vertex of one patch is located in the other's
 * embedding and its 3-D position interpolated barycentrically ("computing the Barycentric coordinates in 2D
 * embeddings and applying them to 3D surface accordingly"). */

/** Foldover-free embedding of a disk-like patch (one boundary loop, no holes) onto the unit square: `corners` are
 * four distinct boundary vertices in the order of the boundary loop (the direction its triangles walk their boundary
 * edges), mapped to (0, 0), (1, 0), (1, 1), (0, 1); the boundary between consecutive corners goes onto the square's
 * side by the arc length of its 3-D edges; every interior vertex is the mean-value-weighted (Floater 2003) mean of
 * its neighbours (a sparse LU solve). Mean-value weights are positive and the square convex, so no triangle flips
 * (Tutte, Floater) unless a triangle has all three vertices on one side of the square; such a patch (or corners that
 * leave one) is rejected. Throws InputError for a mesh that is not disk-like (ValidateDiskLikeMesh), a corner out of
 * range, repeated, off the boundary or out of loop order, or a triangle degenerate in the embedding. */
PointMatrix<2>
EmbedPatchOnUnitSquare(const PointMatrix<3> & vertices,
                       const TriangleMatrix & triangles,
                       const std::array<int, 4> & corners);

/** The mean-value embedding of a disk-like patch whose boundary loop is held at the rows of `boundary` (#V by 2; the
 * rows of interior vertices are ignored): the common domain of two patches of one connectivity, the second embedded
 * with the first one's boundary (EmbedPatchOnUnitSquare) so that their boundaries coincide. On a convex boundary
 * polygon the result does not fold (Tutte, Floater). Throws InputError for a patch that is not disk-like, a row
 * count other than #V, a non-finite boundary position, and a triangle degenerate or flipped in the result. */
PointMatrix<2>
EmbedPatchWithBoundary(const PointMatrix<3> & vertices,
                       const TriangleMatrix & triangles,
                       const PointMatrix<2> & boundary);

/** Where a query point lies in a 2-D triangle mesh: the triangle's row and the point's barycentric coordinates with
 * respect to its three vertices (in the triangle's vertex order; they sum to 1 and are all >= 0 up to rounding).
 * Triangle is -1 (and Barycentric zero) for a query farther than the location tolerance from every triangle. */
struct PointLocation
{
  int Triangle{ -1 };
  Eigen::Vector3d Barycentric{ Eigen::Vector3d::Zero() };
};

/** Locates every row of `queries` in the 2-D mesh `uv`/`triangles` (non-overlapping triangles, e.g. a foldover-free
 * embedding): a KD-tree (nanoflann) over the triangles' centroids gives candidates, the k nearest are tested by their
 * barycentric coordinates, k doubling until a triangle contains the point or no farther centroid can belong to a
 * triangle that contains it (farther than the largest centroid-to-vertex distance). Among containing triangles the
 * one where the point is deepest (largest smallest barycentric coordinate) wins. A point outside every triangle by at
 * most 1e-9 of the mesh's bounding-box diagonal (rounding) gets the nearest triangle and the barycentric coordinates
 * of its nearest point on it (clamped: all in [0, 1]); a point farther outside gets Triangle = -1. Throws InputError
 * for an empty mesh, an out-of-range index or a non-finite coordinate. */
std::vector<PointLocation>
LocatePoints(const PointMatrix<2> & uv, const TriangleMatrix & triangles, const PointMatrix<2> & queries);

/** The source patch resampled on the target's connectivity: every row of `targetUV` located in the source
 * parameterization `sourceUV`/`sourceTriangles` (LocatePoints) and its 3-D position interpolated from
 * `sourceVertices3D` with the barycentric coordinates found there. Row i of the result is target vertex i. Throws
 * InputError for mismatched row counts, out-of-range indices, or a target point outside the source domain. */
PointMatrix<3>
ResamplePatch(const PointMatrix<3> & sourceVertices3D,
              const PointMatrix<2> & sourceUV,
              const TriangleMatrix & sourceTriangles,
              const PointMatrix<2> & targetUV);

} // namespace foldfree
