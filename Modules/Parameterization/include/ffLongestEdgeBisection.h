#pragma once

#include "ffTriangleMeshTopology.h"

#include <array>
#include <functional>
#include <map>
#include <vector>

namespace foldfree
{

/** \class LongestEdgeBisection
 * \brief Rivara's longest-edge bisection (LEPP) of a conforming triangle mesh, measured in a fixed reference domain:
 * a triangle is refined by bisecting the terminal edge of its longest-edge propagation path, both triangles on that
 * edge at once, until the triangle itself is split. The mesh stays conforming and, by Rivara's theorem, no angle falls
 * below half the smallest angle of the initial mesh however deep the refinement goes, which is what lets the
 * piecewise-linear interpolant of a smooth map converge to it.
 *
 * The caller owns the vertices: `NewVertex(a, b)` must add the midpoint of edge ab (in the reference domain, and in
 * whatever else it keeps per vertex) and return its index. \ingroup FoldFreeParameterization
 */
class LongestEdgeBisection
{
public:
  using Triangle = std::array<int, 3>;
  using VertexFactory = std::function<int(int, int)>;

  /** `reference` (one row per vertex, growing with NewVertex) must outlive the refinement. */
  LongestEdgeBisection(const TriangleMatrix & triangles, const PointMatrix<2> & reference, VertexFactory newVertex);

  /** Splits triangle `t` (and whatever its propagation path needs). A split triangle keeps its index for one child
   * and appends the other; returns the number of vertices added. */
  Eigen::Index
  Refine(Eigen::Index t);

  const std::vector<Triangle> &
  GetTriangles() const
  {
    return m_Triangles;
  }

  TriangleMatrix
  GetTriangleMatrix() const;

private:
  using Edge = std::pair<int, int>;

  static Edge
  Key(int a, int b)
  {
    return { std::min(a, b), std::max(a, b) };
  }

  /** The corner opposite the longest edge of triangle t (ties broken by vertex index, so both triangles on an edge
   * agree on whether it is their longest). */
  int
  LongestEdgeCorner(Eigen::Index t) const;

  Eigen::Index
  Neighbour(Eigen::Index t, const Edge & edge) const;

  void
  Attach(Eigen::Index t);

  void
  Detach(Eigen::Index t);

  void
  BisectEdge(const Edge & edge);

  std::vector<Triangle> m_Triangles;
  const PointMatrix<2> & m_Reference;
  VertexFactory m_NewVertex;
  std::map<Edge, std::array<Eigen::Index, 2>> m_EdgeTriangles;
};

} // namespace foldfree
