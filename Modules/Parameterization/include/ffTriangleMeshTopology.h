#pragma once

#include "ffPointMatrix.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace foldfree
{

/** #T by 3 vertex indices of a triangle mesh, one triangle per row. */
using TriangleMatrix = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/** The boundary loops of a triangle mesh: each loop is its vertices in order, walking each boundary edge in the
 * direction of its triangle (so a counter-clockwise mesh gives counter-clockwise outer loops). Loops are sorted by
 * length, the longest first. Throws InputError (beginning with `context`) for an edge used by more than two
 * triangles, or by two triangles in the same direction (inconsistent orientation), or a vertex where two boundary
 * loops touch. */
std::vector<std::vector<int>>
BoundaryLoops(const TriangleMatrix & triangles, Eigen::Index vertexCount, const std::string & context);

/** Checks that `vertices`/`triangles` form an orientable 2-manifold with boundary, one connected component, no
 * degenerate or out-of-range triangle, and at least one boundary loop; returns its boundary loops (BoundaryLoops).
 * Throws InputError beginning with `context` and naming the first offending triangle, edge or vertex. */
std::vector<std::vector<int>>
ValidateDiskLikeMesh(const PointMatrix<3> & vertices, const TriangleMatrix & triangles, const std::string & context);

} // namespace foldfree
