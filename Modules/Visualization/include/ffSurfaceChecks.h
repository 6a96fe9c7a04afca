#pragma once

#include "ffTriangleSurface.h"

#include <utility>
#include <vector>

namespace foldfree
{

/** \class SurfaceCheckReport
 * \brief The numbers that make a fold or a topology change of a surface visible (thesis Fig. 4-5).
 * \ingroup FoldFreeVisualization
 */
struct SurfaceCheckReport
{
  /** Rows of Vertices, referenced by a triangle or not. */
  Eigen::Index Vertices{ 0 };
  Eigen::Index Triangles{ 0 };
  /** Distinct undirected edges. */
  Eigen::Index Edges{ 0 };
  /** Edges of exactly one triangle. */
  Eigen::Index BoundaryEdges{ 0 };
  /** Edges of three or more triangles. */
  Eigen::Index NonManifoldEdges{ 0 };
  /** Triangles with a repeated corner or zero area. */
  Eigen::Index DegenerateTriangles{ 0 };
  /** Connected components (triangles connected through shared vertices; unreferenced vertices not counted). */
  int Components{ 0 };
  /** V - E + F over the referenced vertices. */
  long EulerCharacteristic{ 0 };
  /** No boundary and no non-manifold edge. */
  bool Closed{ false };
  /** Every manifold edge is traversed in opposite directions by its two triangles. */
  bool ConsistentlyOriented{ false };
  /** Pairs of triangles that intersect other than along the edge or at the corner they share (closer than 1e-8 of
   * the bounding-box diagonal counts as touching); triangles with a repeated corner are left out. -1 when not
   * computed. */
  Eigen::Index SelfIntersectingPairs{ -1 };
  /** The first pairs found (at most a few), for error messages. */
  std::vector<std::pair<Eigen::Index, Eigen::Index>> SelfIntersectionExamples;
};

/** Topology, orientation and (when `findSelfIntersections`) self-intersections of `surface`. The self-intersection
 * search uses a spatial grid of triangle bounding boxes, not all O(T^2) pairs. These functions throw InputError for a
 * corner index out of range or a non-finite coordinate. */
SurfaceCheckReport
CheckSurface(const TriangleSurface & surface, bool findSelfIntersections = true);

/** Connected components of the triangles (through shared vertices).
 * @param[out] components  #T component index per triangle, 0..count-1
 * @return count */
int
TriangleComponents(const TriangleSurface & surface, Eigen::VectorXi & components);

/** The triangles of `surface` whose component is `component`, as a surface of their own (vertices renumbered,
 * arrays dropped). */
TriangleSurface
ExtractComponent(const TriangleSurface & surface, const Eigen::VectorXi & components, int component);

/** Signed enclosed volume (divergence theorem); positive for a closed surface with outward normals. */
double
SignedVolume(const TriangleSurface & surface);

/** Generalized winding number of the closed surface at `point` (sum of signed solid angles over 4 pi): 1 inside a
 * closed surface with outward normals, 0 outside, -1 inside an inward-oriented one. */
double
WindingNumber(const TriangleSurface & surface, const Eigen::Vector3d & point);

/** Number of pairs (a triangle of `a`, a triangle of `b`) that intersect or come closer than 1e-8 of the common
 * bounding-box diagonal, found through a spatial grid. The surfaces are taken to share no vertex. */
Eigen::Index
CountIntersectingTrianglePairs(const TriangleSurface & a, const TriangleSurface & b);

} // namespace foldfree
