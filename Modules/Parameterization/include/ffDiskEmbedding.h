#pragma once

#include "ffTriangleMeshTopology.h"

#include <Eigen/SparseCore>

#include <string>
#include <vector>

namespace foldfree
{

/** Where the outer boundary loop goes (by arc length of its 3-D edges). */
enum class ConvexBoundary
{
  Circle,
  Square
};

/** A disk-like triangle mesh with its interior holes filled virtually, and its 2-D embedding. Rows of `Vertices` and
 * `UV` are the input vertices first and in order, then one virtual vertex per hole (its 3-D centroid); `Triangles`
 * are the input triangles first, then the fans that fill the holes. */
struct DiskEmbedding
{
  PointMatrix<3> Vertices;
  PointMatrix<2> UV;
  TriangleMatrix Triangles;
  Eigen::Index InputVertices{ 0 };
  Eigen::Index InputTriangles{ 0 };
  /** The outer loop (the longest boundary) and the holes, as BoundaryLoops returns them. */
  std::vector<std::vector<int>> Loops;
};

/** Mean-value (Floater 2003) embedding onto a convex domain in [0, 1]^2: the outer loop on a circle (centre (0.5,
 * 0.5), radius 0.5) or the unit square by arc length, counter-clockwise; every other vertex, the holes' virtual
 * centres included, the weighted mean of its neighbours (a sparse LU solve). Mean-value weights are positive, so by
 * Tutte's and Floater's theorems no triangle flips, real or virtual (every hole stays a star-shaped polygon).
 * Throws InputError (ValidateDiskLikeMesh) beginning with `context`. */
DiskEmbedding
EmbedDisk(const PointMatrix<3> & vertices,
          const TriangleMatrix & triangles,
          ConvexBoundary boundary,
          const std::string & context);

/** The mean-value interior of a 2-D embedding (Floater 2003): every vertex that a triangle uses and that is not
 * `fixed` (#V flags) becomes the mean-value-weighted mean of its neighbours, w_ij = (tan(alpha/2) + tan(beta/2)) /
 * |v_j - v_i| from the 3-D `vertices` (a sparse LU solve); the other rows of `uv` (#V by 2) are kept. With the fixed
 * vertices on a convex polygon the weights are positive and nothing flips (Tutte, Floater). Throws InputError
 * beginning with `context` when the system is singular. */
void
SolveMeanValueInterior(const PointMatrix<3> & vertices,
                       const TriangleMatrix & triangles,
                       const std::vector<char> & fixed,
                       PointMatrix<2> & uv,
                       const std::string & context);

/** Twice the signed area of every triangle of a 2-D mesh (positive: counter-clockwise). */
Eigen::VectorXd
DoubleSignedAreas(const PointMatrix<2> & uv, const TriangleMatrix & triangles);

/** The cotangent-weight Laplacian of the 3-D mesh (#V by #V, symmetric positive semi-definite: the stiffness matrix
 * of linear elements). */
Eigen::SparseMatrix<double>
CotangentLaplacian(const PointMatrix<3> & vertices, const TriangleMatrix & triangles);

} // namespace foldfree
