#pragma once

#include "ffTriangleSurface.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace foldfree::detail
{

using Triangle3 = std::array<Eigen::Vector3d, 3>;

/** The distance below which two triangles count as touching: 1e-8 of the bounding-box diagonal of what is checked.
 * Relative, so that the answer does not change with the unit (mm or m); large enough to absorb the rounding of
 * coordinates computed in double precision, small enough that no two triangles of a real mesh that are not neighbours
 * come that close. */
double
IntersectionTolerance(const Eigen::AlignedBox3d & bounds);

/** Whether two triangles (in any orientation, possibly degenerate) come closer than `tolerance` (separating-axis
 * test over the two normals, the nine edge-edge cross products and the in-plane edge normals, which also covers
 * coplanar pairs). For triangles that share no vertex. */
bool
TrianglesIntersect(const Triangle3 & a, const Triangle3 & b, double tolerance);

/** Whether segment pq comes closer than `tolerance` to triangle t. */
bool
SegmentIntersectsTriangle(const Eigen::Vector3d & p, const Eigen::Vector3d & q, const Triangle3 & t, double tolerance);

/** The self-intersection predicate for two different triangles of one surface, chosen by the vertices they share:
 * - none: TrianglesIntersect;
 * - one corner v: the planes meet on a line through v, and each triangle meets that line in a segment starting at v,
 *   so they overlap beyond v exactly when the edge opposite v of one of them reaches the other triangle (this covers
 *   the coplanar case too);
 * - one edge: triangles that are not coplanar meet only along the edge, so they intersect when they are coplanar
 *   (each third corner within `tolerance` of the other's plane) and on the same side of the edge: folded flat;
 * - three corners: the same triangle twice, which overlaps itself.
 * Triangles with a repeated corner are not surfaces and must be left out by the caller. */
bool
SurfaceTrianglesIntersect(const TriangleSurface & surface, Eigen::Index i, Eigen::Index j, double tolerance);

/** The corners of triangle t of `surface`. */
inline Triangle3
TriangleCorners(const TriangleSurface & surface, Eigen::Index t)
{
  return { surface.Vertices.row(surface.Triangles(t, 0)).transpose(),
           surface.Vertices.row(surface.Triangles(t, 1)).transpose(),
           surface.Vertices.row(surface.Triangles(t, 2)).transpose() };
}

} // namespace foldfree::detail
