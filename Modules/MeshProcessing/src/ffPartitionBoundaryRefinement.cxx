#include "ffPartitionBoundaryRefinement.h"

#include "ffInputError.h"

#include <maxflow/graph.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace foldfree
{

namespace
{

void
ValidateTriangles(const TriangleMatrix & triangles, Eigen::Index vertexCount, const std::string & context)
{
  if (triangles.rows() == 0)
  {
    throw InputError(context + ": the mesh has no triangles");
  }
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int index = triangles(t, c);
      if (index < 0 || (vertexCount >= 0 && index >= vertexCount))
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " has corner index " + std::to_string(index) +
                         " outside the vertex range");
      }
    }
    if (triangles(t, 0) == triangles(t, 1) || triangles(t, 1) == triangles(t, 2) || triangles(t, 0) == triangles(t, 2))
    {
      throw InputError(context + ": triangle " + std::to_string(t) + " repeats a corner");
    }
  }
}

double
EdgeLength(const PointMatrix<3> & vertices, const FaceDualGraph::Edge & edge)
{
  return (vertices.row(edge.Vertex0) - vertices.row(edge.Vertex1)).norm();
}

bool
IsPair(int r0, int r1, int a, int b)
{
  return (r0 == a && r1 == b) || (r0 == b && r1 == a);
}

void
CheckVertexRange(const FaceDualGraph & graph, Eigen::Index vertexCount, const std::string & context)
{
  if (graph.VertexEnd() > vertexCount)
  {
    throw InputError(context + ": the triangles use vertex " + std::to_string(graph.VertexEnd() - 1) + " of " +
                     std::to_string(vertexCount));
  }
}

} // namespace

FaceDualGraph::FaceDualGraph(const TriangleMatrix & triangles, Eigen::Index vertexCount) : m_Faces(triangles.rows())
{
  ValidateTriangles(triangles, vertexCount, "FaceDualGraph");
  m_VertexEnd = triangles.maxCoeff() + 1;
  std::unordered_map<std::uint64_t, std::vector<int>> edgeFaces;
  edgeFaces.reserve(static_cast<std::size_t>(triangles.rows()) * 2);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = std::min(triangles(t, c), triangles(t, (c + 1) % 3));
      const int b = std::max(triangles(t, c), triangles(t, (c + 1) % 3));
      const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32U) |
                                static_cast<std::uint64_t>(static_cast<std::uint32_t>(b));
      edgeFaces[key].push_back(static_cast<int>(t));
    }
  }
  std::vector<Edge> & dual = m_Edges;
  dual.reserve(static_cast<std::size_t>(triangles.rows()) * 3 / 2);
  for (const auto & entry : edgeFaces)
  {
    const int v0 = static_cast<int>(entry.first >> 32U);
    const int v1 = static_cast<int>(entry.first & 0xffffffffU);
    const std::vector<int> & faces = entry.second;
    for (std::size_t i = 0; i < faces.size(); ++i)
    {
      for (std::size_t j = i + 1; j < faces.size(); ++j)
      {
        if (faces[i] != faces[j])
        {
          dual.push_back(Edge{ faces[i], faces[j], v0, v1 });
        }
      }
    }
  }
  // Deterministic order, independent of the hash map's iteration order.
  std::sort(dual.begin(),
            dual.end(),
            [](const Edge & x, const Edge & y)
            {
              return std::make_pair(std::make_pair(x.Face0, x.Face1), std::make_pair(x.Vertex0, x.Vertex1)) <
                     std::make_pair(std::make_pair(y.Face0, y.Face1), std::make_pair(y.Vertex0, y.Vertex1));
            });
  m_Incident.resize(static_cast<std::size_t>(m_Faces));
  for (std::size_t e = 0; e < dual.size(); ++e)
  {
    m_Incident[static_cast<std::size_t>(dual[e].Face0)].push_back(static_cast<int>(e));
    m_Incident[static_cast<std::size_t>(dual[e].Face1)].push_back(static_cast<int>(e));
  }
}

Eigen::VectorXi
RefineRegionBoundary(const PointMatrix<3> & vertices,
                     const TriangleMatrix & triangles,
                     const Eigen::VectorXi & regions,
                     const Eigen::VectorXd & attribute,
                     int regionA,
                     int regionB,
                     int rings,
                     double sigma)
{
  return RefineRegionBoundary(
    vertices, FaceDualGraph(triangles, vertices.rows()), regions, attribute, regionA, regionB, rings, sigma);
}

Eigen::VectorXi
RefineRegionBoundary(const PointMatrix<3> & vertices,
                     const FaceDualGraph & graph,
                     const Eigen::VectorXi & regions,
                     const Eigen::VectorXd & attribute,
                     int regionA,
                     int regionB,
                     int rings,
                     double sigma)
{
  const std::string context = "RefineRegionBoundary";
  CheckVertexRange(graph, vertices.rows(), context);
  if (!vertices.allFinite())
  {
    throw InputError(context + ": a vertex coordinate is NaN or infinite");
  }
  const Eigen::Index faceCount = graph.Faces();
  if (regions.size() != faceCount)
  {
    throw InputError(context + ": " + std::to_string(regions.size()) + " region labels for " +
                     std::to_string(faceCount) + " triangles");
  }
  if (attribute.size() != faceCount)
  {
    throw InputError(context + ": " + std::to_string(attribute.size()) + " attribute values for " +
                     std::to_string(faceCount) + " triangles");
  }
  if (!attribute.allFinite())
  {
    throw InputError(context + ": an attribute value is NaN or infinite");
  }
  if (regionA == regionB)
  {
    throw InputError(context + ": regionA and regionB are both " + std::to_string(regionA));
  }
  if (rings < 1)
  {
    throw InputError(context + ": rings must be at least 1, got " + std::to_string(rings));
  }
  if (!std::isfinite(sigma) || sigma < 0.0)
  {
    throw InputError(context + ": sigma must be finite and non-negative (0: automatic), got " + std::to_string(sigma));
  }
  for (const int id : { regionA, regionB })
  {
    if ((regions.array() == id).count() == 0)
    {
      throw InputError(context + ": no triangle has region id " + std::to_string(id));
    }
  }

  const std::vector<FaceDualGraph::Edge> & dual = graph.Edges();
  const std::vector<std::vector<int>> & incident = graph.Incident();
  const auto inAB = [&](int f) { return regions(f) == regionA || regions(f) == regionB; };

  // Band: breadth-first search over faces of A and B from the faces touching the A-B boundary.
  std::vector<int> distance(static_cast<std::size_t>(faceCount), -1);
  std::deque<int> queue;
  for (const FaceDualGraph::Edge & edge : dual)
  {
    if (IsPair(regions(edge.Face0), regions(edge.Face1), regionA, regionB))
    {
      for (const int f : { edge.Face0, edge.Face1 })
      {
        if (distance[static_cast<std::size_t>(f)] < 0)
        {
          distance[static_cast<std::size_t>(f)] = 0;
          queue.push_back(f);
        }
      }
    }
  }
  Eigen::VectorXi refined = regions;
  if (queue.empty())
  {
    return refined;
  }
  while (!queue.empty())
  {
    const int f = queue.front();
    queue.pop_front();
    const int d = distance[static_cast<std::size_t>(f)];
    if (d + 1 > rings - 1)
    {
      continue;
    }
    for (const int e : incident[static_cast<std::size_t>(f)])
    {
      const int g = dual[static_cast<std::size_t>(e)].Face0 == f ? dual[static_cast<std::size_t>(e)].Face1
                                                                 : dual[static_cast<std::size_t>(e)].Face0;
      if (inAB(g) && distance[static_cast<std::size_t>(g)] < 0)
      {
        distance[static_cast<std::size_t>(g)] = d + 1;
        queue.push_back(g);
      }
    }
  }
  std::vector<int> node(static_cast<std::size_t>(faceCount), -1);
  std::vector<int> bandFaces;
  for (Eigen::Index f = 0; f < faceCount; ++f)
  {
    if (distance[static_cast<std::size_t>(f)] >= 0)
    {
      node[static_cast<std::size_t>(f)] = static_cast<int>(bandFaces.size());
      bandFaces.push_back(static_cast<int>(f));
    }
  }

  // Dual edges inside the band and, for sigma = 0, the spread of their attribute differences.
  std::vector<std::size_t> bandEdges;
  for (std::size_t e = 0; e < dual.size(); ++e)
  {
    if (node[static_cast<std::size_t>(dual[e].Face0)] >= 0 && node[static_cast<std::size_t>(dual[e].Face1)] >= 0)
    {
      bandEdges.push_back(e);
    }
  }
  if (sigma == 0.0 && !bandEdges.empty())
  {
    double sum = 0.0;
    double sumSquares = 0.0;
    for (const std::size_t e : bandEdges)
    {
      const double difference = std::abs(attribute(dual[e].Face0) - attribute(dual[e].Face1));
      sum += difference;
      sumSquares += difference * difference;
    }
    const double n = static_cast<double>(bandEdges.size());
    const double mean = sum / n;
    sigma = std::sqrt(std::max(0.0, sumSquares / n - mean * mean));
  }

  using GraphType = maxflow::Graph<double, double, double>;
  GraphType flow(static_cast<int>(bandFaces.size()), static_cast<int>(bandEdges.size()));
  flow.add_node(static_cast<int>(bandFaces.size()));
  double totalCapacity = 0.0;
  for (const std::size_t e : bandEdges)
  {
    const double difference = attribute(dual[e].Face0) - attribute(dual[e].Face1);
    const double affinity = sigma > 0.0 ? std::exp(-difference * difference / (sigma * sigma)) : 1.0;
    const double capacity = EdgeLength(vertices, dual[e]) * affinity;
    totalCapacity += capacity;
    flow.add_edge(
      node[static_cast<std::size_t>(dual[e].Face0)], node[static_cast<std::size_t>(dual[e].Face1)], capacity, capacity);
  }
  const double infinite = 2.0 * totalCapacity + 1.0;
  for (const int f : bandFaces)
  {
    bool tiedToA = false;
    bool tiedToB = false;
    for (const int e : incident[static_cast<std::size_t>(f)])
    {
      const int g = dual[static_cast<std::size_t>(e)].Face0 == f ? dual[static_cast<std::size_t>(e)].Face1
                                                                 : dual[static_cast<std::size_t>(e)].Face0;
      if (node[static_cast<std::size_t>(g)] < 0)
      {
        tiedToA = tiedToA || regions(g) == regionA;
        tiedToB = tiedToB || regions(g) == regionB;
      }
    }
    // Both at once cannot happen (a face of B next to a face of A is a boundary face, so inside the band); keep the
    // own label should a caller's mesh still produce it.
    if (tiedToA && tiedToB)
    {
      tiedToA = regions(f) == regionA;
      tiedToB = !tiedToA;
    }
    if (tiedToA || tiedToB)
    {
      flow.add_tweights(node[static_cast<std::size_t>(f)], tiedToA ? infinite : 0.0, tiedToB ? infinite : 0.0);
    }
  }
  flow.maxflow();
  // The source side is the source search tree (nodes reachable from the source in the residual graph); every other
  // node goes to the sink. (Free nodes must all go the same way: a mix of them is not a minimum cut in general.)
  for (const int f : bandFaces)
  {
    refined(f) =
      flow.what_segment(node[static_cast<std::size_t>(f)], GraphType::SINK) == GraphType::SOURCE ? regionA : regionB;
  }
  return refined;
}

namespace
{

/** The mesh edges (vertex pairs, each once) between a face of region a and a face of region b. */
std::vector<std::pair<int, int>>
RegionBoundaryEdges(const FaceDualGraph & graph,
                    const Eigen::VectorXi & regions,
                    int a,
                    int b,
                    const std::string & context)
{
  if (regions.size() != graph.Faces())
  {
    throw InputError(context + ": " + std::to_string(regions.size()) + " region labels for " +
                     std::to_string(graph.Faces()) + " triangles");
  }
  // An edge between several faces of a and b (non-manifold) is counted once.
  std::vector<std::pair<int, int>> edges;
  for (const FaceDualGraph::Edge & edge : graph.Edges())
  {
    if (IsPair(regions(edge.Face0), regions(edge.Face1), a, b))
    {
      edges.emplace_back(edge.Vertex0, edge.Vertex1);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

} // namespace

double
RegionBoundaryLength(const PointMatrix<3> & vertices,
                     const TriangleMatrix & triangles,
                     const Eigen::VectorXi & regions,
                     int a,
                     int b)
{
  return RegionBoundaryLength(vertices, FaceDualGraph(triangles, vertices.rows()), regions, a, b);
}

double
RegionBoundaryLength(const PointMatrix<3> & vertices,
                     const FaceDualGraph & graph,
                     const Eigen::VectorXi & regions,
                     int a,
                     int b)
{
  CheckVertexRange(graph, vertices.rows(), "RegionBoundaryLength");
  double length = 0.0;
  for (const auto & edge : RegionBoundaryEdges(graph, regions, a, b, "RegionBoundaryLength"))
  {
    length += (vertices.row(edge.first) - vertices.row(edge.second)).norm();
  }
  return length;
}

int
RegionBoundaryEdgeCount(const TriangleMatrix & triangles, const Eigen::VectorXi & regions, int a, int b)
{
  return RegionBoundaryEdgeCount(FaceDualGraph(triangles), regions, a, b);
}

int
RegionBoundaryEdgeCount(const FaceDualGraph & graph, const Eigen::VectorXi & regions, int a, int b)
{
  return static_cast<int>(RegionBoundaryEdges(graph, regions, a, b, "RegionBoundaryEdgeCount").size());
}

} // namespace foldfree
