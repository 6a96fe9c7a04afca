#pragma once

#include "ffPlanarMeshes.h"

#include <string>
#include <vector>

namespace foldfree
{

/** A shape's triangulation from its boundary polygons (Sec. 5.1): the constrained Delaunay triangulation of every
 * polygon's edges (CGAL), refined by Ruppert/Shewchuk's Delaunay mesher until no triangle has an edge longer than
 * `maximumEdge` or an angle below about 20.7 degrees, keeping the faces inside the shape: those an odd number of
 * polygons enclose, so holes stay holes. `polygons` are closed loops (#P by 2 each, the last point not repeating the
 * first), in any orientation. The result is counter-clockwise. Throws InputError beginning with `context` for a
 * polygon with fewer than 3 points or non-finite points, a non-positive maximumEdge, or nothing inside. */
PlanarMesh
TriangulatePolygons(const std::vector<PointMatrix<2>> & polygons, double maximumEdge, const std::string & context);

} // namespace foldfree
