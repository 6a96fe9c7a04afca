#include "ffTriangleMeshTopology.h"

#include "ffInputError.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <numeric>
#include <sstream>

namespace foldfree
{
namespace
{
std::string
EdgeName(int a, int b)
{
  return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
}
} // namespace

std::vector<std::vector<int>>
BoundaryLoops(const TriangleMatrix & triangles, Eigen::Index vertexCount, const std::string & context)
{
  // Directed edges: an interior edge appears once in each direction, a boundary edge once.
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int a = triangles(t, c);
      const int b = triangles(t, (c + 1) % 3);
      if (++directed[{ a, b }] > 1)
      {
        throw InputError(context + ": " + EdgeName(a, b) + " is used twice in the same direction (triangle " +
                         std::to_string(t) +
                         "): the mesh is non-manifold there or its triangles are not consistently oriented");
      }
    }
  }
  std::vector<int> next(std::size_t(vertexCount), -1);
  for (const auto & [edge, count] : directed)
  {
    (void)count;
    if (directed.count({ edge.second, edge.first }) == 0)
    {
      if (next[std::size_t(edge.first)] != -1)
      {
        throw InputError(context + ": vertex " + std::to_string(edge.first) +
                         " lies on two boundary loops (the mesh is non-manifold there)");
      }
      next[std::size_t(edge.first)] = edge.second;
    }
  }
  std::vector<std::vector<int>> loops;
  std::vector<char> visited(std::size_t(vertexCount), 0);
  for (Eigen::Index v = 0; v < vertexCount; ++v)
  {
    if (next[std::size_t(v)] == -1 || visited[std::size_t(v)])
    {
      continue;
    }
    std::vector<int> loop;
    for (int w = int(v); !visited[std::size_t(w)]; w = next[std::size_t(w)])
    {
      visited[std::size_t(w)] = 1;
      loop.push_back(w);
      if (next[std::size_t(w)] == -1)
      {
        throw InputError(context + ": the boundary through vertex " + std::to_string(w) + " does not close");
      }
    }
    loops.push_back(loop);
  }
  std::stable_sort(loops.begin(), loops.end(), [](const auto & a, const auto & b) { return a.size() > b.size(); });
  return loops;
}

std::vector<std::vector<int>>
ValidateDiskLikeMesh(const PointMatrix<3> & vertices, const TriangleMatrix & triangles, const std::string & context)
{
  const Eigen::Index n = vertices.rows();
  if (triangles.rows() == 0)
  {
    throw InputError(context + ": the mesh has no triangles");
  }
  if (!vertices.allFinite())
  {
    throw InputError(context + ": a vertex has a NaN or infinite coordinate");
  }
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (triangles(t, c) < 0 || triangles(t, c) >= n)
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " refers to vertex " +
                         std::to_string(triangles(t, c)) + ", but the mesh has " + std::to_string(n) + " vertices");
      }
    }
    const Eigen::Vector3d a = vertices.row(triangles(t, 0)).transpose();
    const Eigen::Vector3d b = vertices.row(triangles(t, 1)).transpose();
    const Eigen::Vector3d c = vertices.row(triangles(t, 2)).transpose();
    if (triangles(t, 0) == triangles(t, 1) || triangles(t, 1) == triangles(t, 2) ||
        triangles(t, 0) == triangles(t, 2) || !((b - a).cross(c - a).norm() > 0.0))
    {
      throw InputError(context + ": triangle " + std::to_string(t) + " is degenerate (zero area)");
    }
  }
  const auto loops = BoundaryLoops(triangles, n, context);
  if (loops.empty())
  {
    throw InputError(context + ": the mesh has no boundary (a closed surface); texture mapping needs a disk-like "
                               "mesh: cut it open first");
  }
  // One component: union-find over the triangles' vertices; unused vertices are allowed.
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](int v)
  {
    while (parent[std::size_t(v)] != v)
    {
      parent[std::size_t(v)] = parent[std::size_t(parent[std::size_t(v)])];
      v = parent[std::size_t(v)];
    }
    return v;
  };
  std::vector<char> used(std::size_t(n), 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      used[std::size_t(triangles(t, c))] = 1;
      parent[std::size_t(find(triangles(t, c)))] = find(triangles(t, (c + 1) % 3));
    }
  }
  int root = -1;
  for (Eigen::Index v = 0; v < n; ++v)
  {
    if (used[std::size_t(v)])
    {
      if (root == -1)
      {
        root = find(int(v));
      }
      else if (find(int(v)) != root)
      {
        throw InputError(context + ": the mesh has more than one connected component (vertex " + std::to_string(v) +
                         " is not connected to vertex " + std::to_string(root) + ")");
      }
    }
  }
  return loops;
}

} // namespace foldfree
