#pragma once

#include "ffPointMatrix.h"
#include "ffTriangleMeshTopology.h"

#include <Eigen/Core>

#include <vector>

namespace foldfree
{

/** \class FaceDualGraph
 * \brief The dual graph of a triangle mesh: one edge per pair of triangles sharing a mesh edge (every pair at a
 * non-manifold edge), with that mesh edge's vertices, and the dual edges at each face, in a deterministic order.
 * Built once per mesh and shared by the refinement and the boundary measures of every region pair: PartitionAndRefine
 * refines tens to hundreds of pairs, and rebuilding it per call took most of a 35,000-face partition.
 * \ingroup FoldFreeMeshProcessing
 */
class FaceDualGraph
{
public:
  struct Edge
  {
    int Face0;
    int Face1;
    int Vertex0;
    int Vertex1;
  };

  /** Throws InputError for no triangles, a negative or repeated corner index, or one at or above `vertexCount`
   * (when that is >= 0). */
  explicit FaceDualGraph(const TriangleMatrix & triangles, Eigen::Index vertexCount = -1);

  const std::vector<Edge> &
  Edges() const
  {
    return m_Edges;
  }
  /** Per face, the indices into Edges() of its dual edges. */
  const std::vector<std::vector<int>> &
  Incident() const
  {
    return m_Incident;
  }
  Eigen::Index
  Faces() const
  {
    return m_Faces;
  }
  /** One past the largest vertex index the triangles use. */
  Eigen::Index
  VertexEnd() const
  {
    return m_VertexEnd;
  }

private:
  Eigen::Index m_Faces{ 0 };
  Eigen::Index m_VertexEnd{ 0 };
  std::vector<Edge> m_Edges;
  std::vector<std::vector<int>> m_Incident;
};

/** Yu, thesis Ch. 6 Sec. 6.3 (Eq. 6.4): refinement of the boundary between two regions of a face partition by the
 * Boykov-Kolmogorov min-cut/max-flow algorithm on a narrow band of the dual graph.
 *
 * Dual graph: one node per triangle, one edge per pair of triangles sharing a mesh edge (for a non-manifold edge,
 * every pair of its triangles).
 * Band: the faces of regions A and B whose dual-graph distance (walking over faces of A and B only) to a face
 * touching the A-B boundary (a face of A sharing an edge with a face of B, or vice versa) is at most rings - 1;
 * rings = 1 is the faces along the boundary only, the thesis uses 4.
 * Graph: band faces are the nodes; every dual edge between two band faces gets the capacity of Eq. 6.4,
 *   w'_ij = |e_ij| exp(-(attribute_i - attribute_j)^2 / sigma^2),
 * with |e_ij| the 3-D length of the shared edge; a band face sharing an edge with a face of A outside the band is
 * tied to the source (A) and one sharing an edge with a face of B outside the band to the sink (B), with a capacity
 * larger than the sum of all edge capacities ("infinite"). The original labelling satisfies these ties, so the
 * capacity of the refined cut never exceeds that of the original boundary.
 * Band faces on the source side of the minimum cut (reachable from the source in the residual graph) become A, all
 * others B; so a band component without any tie to A (e.g. a small island of A inside B) becomes B. Faces outside the
 * band, and faces of regions other than A and B, are returned unchanged.
 *
 * sigma = 0 selects the standard deviation of |attribute_i - attribute_j| over the dual edges of the band (the
 * thesis's choice for Eq. 6.1); if that is zero too (a uniform attribute), the exponential factor is 1 and the cut
 * is the shortest one.
 * If A and B share no edge, the regions are returned unchanged.
 *
 * Throws InputError for a mesh without triangles, an out-of-range or repeated corner index, NaN/Inf coordinates,
 * regions or attribute of a size other than the triangle count, a NaN/Inf attribute, regionA == regionB, a region id
 * that labels no face, rings < 1, or a negative or non-finite sigma. */
Eigen::VectorXi
RefineRegionBoundary(const PointMatrix<3> & vertices,
                     const TriangleMatrix & triangles,
                     const Eigen::VectorXi & regions,
                     const Eigen::VectorXd & attribute,
                     int regionA,
                     int regionB,
                     int rings = 4,
                     double sigma = 0.0);

/** The same on a FaceDualGraph built once (its triangles must be those of `vertices`). */
Eigen::VectorXi
RefineRegionBoundary(const PointMatrix<3> & vertices,
                     const FaceDualGraph & graph,
                     const Eigen::VectorXi & regions,
                     const Eigen::VectorXd & attribute,
                     int regionA,
                     int regionB,
                     int rings = 4,
                     double sigma = 0.0);

/** Total 3-D length of the mesh edges shared by a face of region a and a face of region b (each edge once).
 * Throws InputError for an out-of-range corner index or a regions vector of a size other than the triangle count. */
double
RegionBoundaryLength(const PointMatrix<3> & vertices,
                     const TriangleMatrix & triangles,
                     const Eigen::VectorXi & regions,
                     int a,
                     int b);

double
RegionBoundaryLength(const PointMatrix<3> & vertices,
                     const FaceDualGraph & graph,
                     const Eigen::VectorXi & regions,
                     int a,
                     int b);

/** Number of mesh edges shared by a face of region a and a face of region b: for a boundary of a given length, the
 * more edges, the more jagged (a straight grid line of n cells has n edges, a staircase covering it many more).
 * Throws InputError like RegionBoundaryLength. */
int
RegionBoundaryEdgeCount(const TriangleMatrix & triangles, const Eigen::VectorXi & regions, int a, int b);

int
RegionBoundaryEdgeCount(const FaceDualGraph & graph, const Eigen::VectorXi & regions, int a, int b);

} // namespace foldfree
