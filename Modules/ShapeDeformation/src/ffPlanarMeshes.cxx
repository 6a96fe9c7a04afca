#include "ffPlanarMeshes.h"

#include "ffInputError.h"

#include <cmath>
#include <sstream>

namespace foldfree
{
namespace
{
std::vector<double>
GridLines(double extent, double step)
{
  std::vector<double> lines;
  for (double x = 0.0; x < extent - 1e-9 * step; x += step)
  {
    lines.push_back(x);
  }
  lines.push_back(extent);
  return lines;
}

double
Cross(const Eigen::RowVector2d & a, const Eigen::RowVector2d & b, const Eigen::RowVector2d & p)
{
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}
} // namespace

PlanarMesh
TriangulateInsideGrid(double width,
                      double height,
                      double step,
                      const std::function<bool(double, double)> & inside,
                      const std::string & context)
{
  if (!(width > 0.0) || !(height > 0.0) || !(step > 0.0) || !std::isfinite(width * height * step))
  {
    throw InputError(context + ": the grid needs a positive width, height and step");
  }
  const std::vector<double> xs = GridLines(width, step);
  const std::vector<double> ys = GridLines(height, step);
  const int columns = int(xs.size());
  std::vector<int> index(xs.size() * ys.size(), -1);
  std::vector<Eigen::RowVector3i> kept;
  for (std::size_t j = 0; j + 1 < ys.size(); ++j)
  {
    for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    {
      if (!(inside(xs[i], ys[j]) && inside(xs[i + 1], ys[j]) && inside(xs[i], ys[j + 1]) &&
            inside(xs[i + 1], ys[j + 1])))
      {
        continue;
      }
      const int a = int(j) * columns + int(i);
      kept.emplace_back(a, a + 1, a + columns + 1);
      kept.emplace_back(a, a + columns + 1, a + columns);
    }
  }
  if (kept.empty())
  {
    throw InputError(context + ": no grid cell lies inside the shape");
  }
  PlanarMesh mesh;
  int used = 0;
  for (const auto & t : kept)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (index[std::size_t(t[c])] < 0)
      {
        index[std::size_t(t[c])] = used++;
      }
    }
  }
  mesh.Vertices.resize(used, 2);
  for (std::size_t v = 0; v < index.size(); ++v)
  {
    if (index[v] >= 0)
    {
      mesh.Vertices.row(index[v]) << xs[v % xs.size()], ys[v / xs.size()];
    }
  }
  mesh.Triangles.resize(Eigen::Index(kept.size()), 3);
  for (std::size_t t = 0; t < kept.size(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      mesh.Triangles(Eigen::Index(t), c) = index[std::size_t(kept[t][c])];
    }
  }
  return mesh;
}

PlanarMesh
TriangulateRectangle(double width, double height, double step)
{
  return TriangulateInsideGrid(
    width, height, step, [](double, double) { return true; }, "rectangle");
}

std::vector<int>
InsertPoints(PlanarMesh & mesh, const PointMatrix<2> & points, double snap, const std::string & context)
{
  std::vector<int> result;
  for (Eigen::Index p = 0; p < points.rows(); ++p)
  {
    const Eigen::RowVector2d point = points.row(p);
    std::ostringstream name;
    name << context << ": point " << p + 1 << " (" << point.x() << ", " << point.y() << ")";
    if (!point.allFinite())
    {
      throw InputError(name.str() + " is not finite");
    }
    Eigen::Index nearest = 0;
    const double distance = std::sqrt((mesh.Vertices.rowwise() - point).rowwise().squaredNorm().minCoeff(&nearest));
    int vertex = -1;
    if (distance <= snap)
    {
      vertex = int(nearest);
    }
    else
    {
      // The containing triangle: all three edge functions non-negative (relative to the triangle's size).
      Eigen::Index found = -1;
      int onEdge = -1;
      for (Eigen::Index t = 0; t < mesh.Triangles.rows() && found < 0; ++t)
      {
        const Eigen::RowVector2d a = mesh.Vertices.row(mesh.Triangles(t, 0));
        const Eigen::RowVector2d b = mesh.Vertices.row(mesh.Triangles(t, 1));
        const Eigen::RowVector2d c = mesh.Vertices.row(mesh.Triangles(t, 2));
        const double area = Cross(a, b, c);
        const double w[3] = { Cross(b, c, point) / area, Cross(c, a, point) / area, Cross(a, b, point) / area };
        const double tolerance = 1e-12;
        if (w[0] >= -tolerance && w[1] >= -tolerance && w[2] >= -tolerance)
        {
          found = t;
          for (int k = 0; k < 3; ++k)
          {
            if (std::abs(w[k]) <= tolerance)
            {
              onEdge = k; // the edge opposite corner k
            }
          }
        }
      }
      if (found < 0)
      {
        throw InputError(name.str() + " lies outside the domain");
      }
      vertex = int(mesh.Vertices.rows());
      mesh.Vertices.conservativeResize(vertex + 1, 2);
      mesh.Vertices.row(vertex) = point;
      std::vector<Eigen::RowVector3i> rows;
      if (onEdge < 0)
      {
        const Eigen::RowVector3i t = mesh.Triangles.row(found);
        mesh.Triangles.row(found) << t[0], t[1], vertex;
        rows.emplace_back(t[1], t[2], vertex);
        rows.emplace_back(t[2], t[0], vertex);
      }
      else
      {
        const int a = mesh.Triangles(found, (onEdge + 1) % 3);
        const int b = mesh.Triangles(found, (onEdge + 2) % 3);
        for (Eigen::Index t = 0; t < mesh.Triangles.rows(); ++t)
        {
          for (int c = 0; c < 3; ++c)
          {
            const int u = mesh.Triangles(t, c);
            const int w = mesh.Triangles(t, (c + 1) % 3);
            if ((u == a && w == b) || (u == b && w == a))
            {
              const int opposite = mesh.Triangles(t, (c + 2) % 3);
              mesh.Triangles.row(t) << u, vertex, opposite;
              rows.emplace_back(vertex, w, opposite);
              break;
            }
          }
        }
      }
      const Eigen::Index old = mesh.Triangles.rows();
      mesh.Triangles.conservativeResize(old + Eigen::Index(rows.size()), 3);
      for (std::size_t k = 0; k < rows.size(); ++k)
      {
        mesh.Triangles.row(old + Eigen::Index(k)) = rows[k];
      }
    }
    for (std::size_t q = 0; q < result.size(); ++q)
    {
      if (result[q] == vertex)
      {
        throw InputError(name.str() + " falls on the same mesh vertex as point " + std::to_string(q + 1) +
                         " (duplicate constraints)");
      }
    }
    result.push_back(vertex);
  }
  return result;
}

} // namespace foldfree
