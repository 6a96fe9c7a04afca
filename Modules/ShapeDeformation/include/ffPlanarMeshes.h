#pragma once

#include "ffTriangleMeshTopology.h"

#include <functional>
#include <string>
#include <vector>

namespace foldfree
{

/** A planar triangle mesh: #V by 2 vertices, #T by 3 counter-clockwise triangles. */
struct PlanarMesh
{
  PointMatrix<2> Vertices;
  TriangleMatrix Triangles;
};

/** The rectangle [0, width] x [0, height] as a grid of square cells of side `step` (the last row and column may be
 * narrower), each split into two triangles along the same diagonal (Sec. 5.1 prefers triangles to quads). Throws
 * InputError for non-positive sizes or step. */
PlanarMesh
TriangulateRectangle(double width, double height, double step);

/** The cells of that grid whose four corners `inside` accepts, as a mesh (vertices no cell uses are dropped). Throws
 * InputError naming `context` when no cell is inside. */
PlanarMesh
TriangulateInsideGrid(double width,
                      double height,
                      double step,
                      const std::function<bool(double, double)> & inside,
                      const std::string & context);

/** Makes each of `points` (#P by 2) a vertex of `mesh`: a point on a vertex (within `snap`) is that vertex, a point on
 * an edge splits the edge (and both its triangles), a point inside a triangle splits it in three. Returns the vertex
 * of each point. Throws InputError, naming the point by its 1-based row and `context`, for a point outside the
 * mesh or two points on the same vertex. */
std::vector<int>
InsertPoints(PlanarMesh & mesh, const PointMatrix<2> & points, double snap, const std::string & context);

} // namespace foldfree
