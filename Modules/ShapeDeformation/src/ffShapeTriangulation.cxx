#include "ffShapeTriangulation.h"

#include "ffInputError.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <cmath>
#include <list>
#include <map>

namespace foldfree
{
namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_2<Kernel>;
using FaceBase = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Triangulation = CGAL::Constrained_Delaunay_triangulation_2<Kernel, DataStructure, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Triangulation>;
using Point = Kernel::Point_2;

// The nesting depth of every face: 0 outside, +1 across each constrained edge (CGAL's "mark domains" walk).
std::map<Triangulation::Face_handle, int>
NestingDepths(const Triangulation & triangulation)
{
  std::map<Triangulation::Face_handle, int> depth;
  std::list<std::pair<Triangulation::Face_handle, int>> border{ { triangulation.infinite_face(), 0 } };
  while (!border.empty())
  {
    const auto [start, level] = border.front();
    border.pop_front();
    if (depth.count(start))
    {
      continue;
    }
    std::list<Triangulation::Face_handle> queue{ start };
    while (!queue.empty())
    {
      const Triangulation::Face_handle face = queue.front();
      queue.pop_front();
      if (depth.count(face))
      {
        continue;
      }
      depth[face] = level;
      for (int i = 0; i < 3; ++i)
      {
        const Triangulation::Face_handle neighbour = face->neighbor(i);
        if (depth.count(neighbour))
        {
          continue;
        }
        if (triangulation.is_constrained(Triangulation::Edge(face, i)))
        {
          border.emplace_back(neighbour, level + 1);
        }
        else
        {
          queue.push_back(neighbour);
        }
      }
    }
  }
  return depth;
}
} // namespace

PlanarMesh
TriangulatePolygons(const std::vector<PointMatrix<2>> & polygons, double maximumEdge, const std::string & context)
{
  if (!(maximumEdge > 0.0) || !std::isfinite(maximumEdge))
  {
    throw InputError(context + ": the triangle size must be positive");
  }
  Triangulation triangulation;
  for (std::size_t p = 0; p < polygons.size(); ++p)
  {
    const PointMatrix<2> & polygon = polygons[p];
    if (polygon.rows() < 3 || !polygon.allFinite())
    {
      throw InputError(context + ": boundary polygon " + std::to_string(p + 1) + " needs at least 3 finite points");
    }
    for (Eigen::Index k = 0; k < polygon.rows(); ++k)
    {
      const Eigen::RowVector2d a = polygon.row(k);
      const Eigen::RowVector2d b = polygon.row((k + 1) % polygon.rows());
      if ((a - b).norm() > 0.0)
      {
        triangulation.insert_constraint(Point(a.x(), a.y()), Point(b.x(), b.y()));
      }
    }
  }
  // Ruppert refinement: the shape bound 0.125 is the minimum angle of about 20.7 degrees CGAL guarantees; holes are
  // refined too (the mesher's domain is every bounded face) and dropped below by their depth.
  CGAL::refine_Delaunay_mesh_2(triangulation, Criteria(0.125, maximumEdge));
  const auto depth = NestingDepths(triangulation);
  PlanarMesh mesh;
  std::map<Triangulation::Vertex_handle, int> index;
  std::vector<Eigen::RowVector2d> vertices;
  std::vector<Eigen::RowVector3i> triangles;
  for (auto face = triangulation.finite_faces_begin(); face != triangulation.finite_faces_end(); ++face)
  {
    const auto found = depth.find(face);
    if (found == depth.end() || found->second % 2 == 0)
    {
      continue;
    }
    Eigen::RowVector3i corners;
    for (int i = 0; i < 3; ++i)
    {
      const Triangulation::Vertex_handle v = face->vertex(i);
      auto [slot, inserted] = index.try_emplace(v, int(vertices.size()));
      if (inserted)
      {
        vertices.emplace_back(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()));
      }
      corners[i] = slot->second;
    }
    triangles.push_back(corners);
  }
  if (triangles.empty())
  {
    throw InputError(context + ": the boundary polygons enclose nothing");
  }
  mesh.Vertices.resize(Eigen::Index(vertices.size()), 2);
  for (std::size_t v = 0; v < vertices.size(); ++v)
  {
    mesh.Vertices.row(Eigen::Index(v)) = vertices[v];
  }
  mesh.Triangles.resize(Eigen::Index(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    mesh.Triangles.row(Eigen::Index(t)) = triangles[t]; // CGAL's faces are counter-clockwise
  }
  return mesh;
}

} // namespace foldfree
