#include "ffLongestEdgeBisection.h"

namespace foldfree
{

LongestEdgeBisection::LongestEdgeBisection(const TriangleMatrix & triangles,
                                           const PointMatrix<2> & reference,
                                           VertexFactory newVertex)
  : m_Reference(reference), m_NewVertex(std::move(newVertex))
{
  m_Triangles.reserve(std::size_t(triangles.rows()));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    m_Triangles.push_back({ triangles(t, 0), triangles(t, 1), triangles(t, 2) });
    Attach(t);
  }
}

TriangleMatrix
LongestEdgeBisection::GetTriangleMatrix() const
{
  TriangleMatrix triangles(Eigen::Index(m_Triangles.size()), 3);
  for (std::size_t t = 0; t < m_Triangles.size(); ++t)
  {
    triangles.row(Eigen::Index(t)) << m_Triangles[t][0], m_Triangles[t][1], m_Triangles[t][2];
  }
  return triangles;
}

void
LongestEdgeBisection::Attach(Eigen::Index t)
{
  const Triangle & triangle = m_Triangles[std::size_t(t)];
  for (int c = 0; c < 3; ++c)
  {
    auto [it, inserted] =
      m_EdgeTriangles.try_emplace(Key(triangle[c], triangle[(c + 1) % 3]), std::array<Eigen::Index, 2>{ -1, -1 });
    (it->second[0] < 0 ? it->second[0] : it->second[1]) = t;
  }
}

void
LongestEdgeBisection::Detach(Eigen::Index t)
{
  const Triangle & triangle = m_Triangles[std::size_t(t)];
  for (int c = 0; c < 3; ++c)
  {
    const auto it = m_EdgeTriangles.find(Key(triangle[c], triangle[(c + 1) % 3]));
    for (Eigen::Index & side : it->second)
    {
      if (side == t)
      {
        side = -1;
      }
    }
    if (it->second[0] < 0 && it->second[1] < 0)
    {
      m_EdgeTriangles.erase(it);
    }
    else if (it->second[0] < 0)
    {
      std::swap(it->second[0], it->second[1]);
    }
  }
}

int
LongestEdgeBisection::LongestEdgeCorner(Eigen::Index t) const
{
  const Triangle & triangle = m_Triangles[std::size_t(t)];
  int best = 0;
  double bestLength = -1.0;
  Edge bestEdge{ -1, -1 };
  for (int c = 0; c < 3; ++c)
  {
    const int a = triangle[(c + 1) % 3];
    const int b = triangle[(c + 2) % 3];
    const double length = (m_Reference.row(a) - m_Reference.row(b)).squaredNorm();
    const Edge edge = Key(a, b);
    if (length > bestLength || (length == bestLength && edge < bestEdge))
    {
      best = c;
      bestLength = length;
      bestEdge = edge;
    }
  }
  return best;
}

Eigen::Index
LongestEdgeBisection::Neighbour(Eigen::Index t, const Edge & edge) const
{
  const auto & sides = m_EdgeTriangles.at(edge);
  return sides[0] == t ? sides[1] : sides[0];
}

void
LongestEdgeBisection::BisectEdge(const Edge & edge)
{
  const std::array<Eigen::Index, 2> sides = m_EdgeTriangles.at(edge);
  const int midpoint = m_NewVertex(edge.first, edge.second);
  for (const Eigen::Index t : sides)
  {
    if (t < 0)
    {
      continue;
    }
    const Triangle triangle = m_Triangles[std::size_t(t)];
    int corner = 0;
    while (Key(triangle[(corner + 1) % 3], triangle[(corner + 2) % 3]) != edge)
    {
      ++corner;
    }
    const int c = triangle[corner];
    const int a = triangle[(corner + 1) % 3];
    const int b = triangle[(corner + 2) % 3];
    Detach(t);
    // Both children keep the parent's orientation (c, a, b).
    m_Triangles[std::size_t(t)] = { c, a, midpoint };
    Attach(t);
    m_Triangles.push_back({ c, midpoint, b });
    Attach(Eigen::Index(m_Triangles.size()) - 1);
  }
}

Eigen::Index
LongestEdgeBisection::Refine(Eigen::Index t)
{
  const Triangle original = m_Triangles[std::size_t(t)];
  Eigen::Index added = 0;
  while (m_Triangles[std::size_t(t)] == original)
  {
    // Walk the longest-edge propagation path from t to its terminal edge: the longest edge of both triangles on it,
    // or a boundary edge.
    Eigen::Index current = t;
    for (;;)
    {
      const int corner = LongestEdgeCorner(current);
      const Triangle & triangle = m_Triangles[std::size_t(current)];
      const Edge edge = Key(triangle[(corner + 1) % 3], triangle[(corner + 2) % 3]);
      const Eigen::Index next = Neighbour(current, edge);
      if (next < 0)
      {
        BisectEdge(edge);
        break;
      }
      const int nextCorner = LongestEdgeCorner(next);
      const Triangle & nextTriangle = m_Triangles[std::size_t(next)];
      if (Key(nextTriangle[(nextCorner + 1) % 3], nextTriangle[(nextCorner + 2) % 3]) == edge)
      {
        BisectEdge(edge);
        break;
      }
      current = next;
    }
    ++added;
  }
  return added;
}

} // namespace foldfree
