#pragma once

// Closed, outward-oriented, manifold triangle surfaces for the TetMesh tests, built from analytic shapes so that
// their polyhedral volumes are known in closed form (ffTetMeshTestSurfacesGTest.cxx checks each generator).

#include "ffTriangleSurface.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

namespace foldfree::testing
{

/** Which wall of the thick tube a triangle belongs to (cell array "Wall" of MakeTube). */
enum class TubeWall : int
{
  Outer = 0,
  Inner = 1,
  End = 2
};

namespace detail
{
/** Collects vertices and triangles; quads are split into two triangles along the diagonal a-c. */
class SurfaceBuilder
{
public:
  int
  AddVertex(double x, double y, double z)
  {
    m_Vertices.push_back(Eigen::Vector3d(x, y, z));
    return static_cast<int>(m_Vertices.size()) - 1;
  }

  /** A triangle counter-clockwise seen from outside. */
  void
  AddTriangle(int a, int b, int c, int tag = 0)
  {
    m_Triangles.push_back(Eigen::Vector3i(a, b, c));
    m_Tags.push_back(tag);
  }

  /** A planar or nearly planar quad a-b-c-d, counter-clockwise seen from outside. */
  void
  AddQuad(int a, int b, int c, int d, int tag = 0)
  {
    AddTriangle(a, b, c, tag);
    AddTriangle(a, c, d, tag);
  }

  /** The surface; with `tagName`, the tags become a cell array of that name. */
  TriangleSurface
  Build(const char * tagName = nullptr) const
  {
    TriangleSurface surface;
    surface.Vertices.resize(static_cast<Eigen::Index>(m_Vertices.size()), 3);
    for (std::size_t k = 0; k < m_Vertices.size(); ++k)
    {
      surface.Vertices.row(static_cast<Eigen::Index>(k)) = m_Vertices[k].transpose();
    }
    surface.Triangles.resize(static_cast<Eigen::Index>(m_Triangles.size()), 3);
    Eigen::MatrixXd tags(static_cast<Eigen::Index>(m_Triangles.size()), 1);
    for (std::size_t k = 0; k < m_Triangles.size(); ++k)
    {
      surface.Triangles.row(static_cast<Eigen::Index>(k)) = m_Triangles[k].transpose();
      tags(static_cast<Eigen::Index>(k), 0) = m_Tags[k];
    }
    if (tagName)
    {
      surface.CellData.push_back(NamedArray{ tagName, tags });
    }
    return surface;
  }

private:
  std::vector<Eigen::Vector3d> m_Vertices;
  std::vector<Eigen::Vector3i> m_Triangles;
  std::vector<int> m_Tags;
};

constexpr double Pi = 3.14159265358979323846;
} // namespace detail

/** The axis-aligned box [lower, upper]: 8 vertices, 12 triangles (two per face). */
inline TriangleSurface
MakeBox(const Eigen::Vector3d & lower, const Eigen::Vector3d & upper)
{
  detail::SurfaceBuilder builder;
  // Corner (i, j, k) is vertex i + 2 j + 4 k, at lower or upper in each coordinate.
  for (int k = 0; k < 2; ++k)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int i = 0; i < 2; ++i)
      {
        builder.AddVertex(i ? upper.x() : lower.x(), j ? upper.y() : lower.y(), k ? upper.z() : lower.z());
      }
    }
  }
  auto v = [](int i, int j, int k) { return i + 2 * j + 4 * k; };
  builder.AddQuad(v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0)); // x = lower: e_z x e_y = -e_x
  builder.AddQuad(v(1, 0, 0), v(1, 1, 0), v(1, 1, 1), v(1, 0, 1)); // x = upper: e_y x e_z = +e_x
  builder.AddQuad(v(0, 0, 0), v(1, 0, 0), v(1, 0, 1), v(0, 0, 1)); // y = lower: e_x x e_z = -e_y
  builder.AddQuad(v(0, 1, 0), v(0, 1, 1), v(1, 1, 1), v(1, 1, 0)); // y = upper: e_z x e_x = +e_y
  builder.AddQuad(v(0, 0, 0), v(0, 1, 0), v(1, 1, 0), v(1, 0, 0)); // z = lower: e_y x e_x = -e_z
  builder.AddQuad(v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1)); // z = upper: e_x x e_y = +e_z
  return builder.Build();
}

/** A UV sphere of radius `radius` about `centre`: `around` meridians, `rings` latitude bands (poles are single
 * vertices), every vertex on the sphere. */
inline TriangleSurface
MakeSphere(double radius, const Eigen::Vector3d & centre, int around, int rings)
{
  detail::SurfaceBuilder builder;
  const int north = builder.AddVertex(centre.x(), centre.y(), centre.z() + radius);
  // Ring i = 1..rings-1 at polar angle pi i / rings; vertex (i, j) is 1 + (i - 1) around + j.
  for (int i = 1; i < rings; ++i)
  {
    const double polar = detail::Pi * i / rings;
    for (int j = 0; j < around; ++j)
    {
      const double azimuth = 2.0 * detail::Pi * j / around;
      builder.AddVertex(centre.x() + radius * std::sin(polar) * std::cos(azimuth),
                        centre.y() + radius * std::sin(polar) * std::sin(azimuth),
                        centre.z() + radius * std::cos(polar));
    }
  }
  const int south = builder.AddVertex(centre.x(), centre.y(), centre.z() - radius);
  auto v = [around](int i, int j) { return 1 + (i - 1) * around + (j % around); };
  // e_polar x e_azimuth = e_r: first along increasing polar angle, then along increasing azimuth.
  for (int j = 0; j < around; ++j)
  {
    builder.AddTriangle(north, v(1, j), v(1, j + 1));
    for (int i = 1; i + 1 < rings; ++i)
    {
      builder.AddQuad(v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
    }
    builder.AddTriangle(south, v(rings - 1, j + 1), v(rings - 1, j));
  }
  return builder.Build();
}

/** A capped cylinder about the z axis: radius `radius`, z in [0, length], `around` segments, `along` bands of the
 * side wall, each cap a fan about its centre. */
inline TriangleSurface
MakeCylinder(double radius, double length, int around, int along)
{
  detail::SurfaceBuilder builder;
  for (int i = 0; i <= along; ++i)
  {
    for (int j = 0; j < around; ++j)
    {
      const double angle = 2.0 * detail::Pi * j / around;
      builder.AddVertex(radius * std::cos(angle), radius * std::sin(angle), length * i / along);
    }
  }
  const int bottom = builder.AddVertex(0.0, 0.0, 0.0);
  const int top = builder.AddVertex(0.0, 0.0, length);
  auto v = [around](int i, int j) { return i * around + (j % around); };
  for (int j = 0; j < around; ++j)
  {
    for (int i = 0; i < along; ++i)
    {
      builder.AddQuad(v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j)); // e_theta x e_z = e_r
    }
    builder.AddTriangle(top, v(along, j), v(along, j + 1)); // e_r x e_theta = +e_z
    builder.AddTriangle(bottom, v(0, j + 1), v(0, j));      // -e_z
  }
  return builder.Build();
}

/** Exact volume of MakeCylinder: the regular polygon's area times the length. */
inline double
CylinderVolume(double radius, double length, int around)
{
  return 0.5 * around * radius * radius * std::sin(2.0 * detail::Pi / around) * length;
}

/** The thick tube of thesis Fig. 4-1: an open-ended tube along z, inner radius `innerRadius`, outer radius
 * `outerRadius`, z in [0, length], `around` segments, `along` bands. One closed genus-1 surface: the outer wall
 * (normals away from the axis), the inner wall (normals towards the axis) and two annular end rings. Outer-wall
 * vertex (i, j) is i * around + j, inner-wall vertex (i, j) is (along + 1) * around + i * around + j, at angle
 * 2 pi j / around and z = length i / along. The cell array "Wall" holds the TubeWall of each triangle. */
inline TriangleSurface
MakeTube(double innerRadius, double outerRadius, double length, int around, int along)
{
  detail::SurfaceBuilder builder;
  for (double radius : { outerRadius, innerRadius })
  {
    for (int i = 0; i <= along; ++i)
    {
      for (int j = 0; j < around; ++j)
      {
        const double angle = 2.0 * detail::Pi * j / around;
        builder.AddVertex(radius * std::cos(angle), radius * std::sin(angle), length * i / along);
      }
    }
  }
  auto o = [around](int i, int j) { return i * around + (j % around); };
  auto n = [around, along](int i, int j) { return (along + 1) * around + i * around + (j % around); };
  const int outer = static_cast<int>(TubeWall::Outer);
  const int inner = static_cast<int>(TubeWall::Inner);
  const int end = static_cast<int>(TubeWall::End);
  for (int j = 0; j < around; ++j)
  {
    for (int i = 0; i < along; ++i)
    {
      builder.AddQuad(o(i, j), o(i, j + 1), o(i + 1, j + 1), o(i + 1, j), outer); // e_theta x e_z = +e_r
      builder.AddQuad(n(i, j), n(i + 1, j), n(i + 1, j + 1), n(i, j + 1), inner); // e_z x e_theta = -e_r
    }
    builder.AddQuad(n(along, j), o(along, j), o(along, j + 1), n(along, j + 1), end); // e_r x e_theta = +e_z
    builder.AddQuad(n(0, j), n(0, j + 1), o(0, j + 1), o(0, j), end);                 // e_theta x e_r = -e_z
  }
  return builder.Build("Wall");
}

/** Exact volume of MakeTube: the polygonal annulus' area times the length. */
inline double
TubeVolume(double innerRadius, double outerRadius, double length, int around)
{
  return 0.5 * around * (outerRadius * outerRadius - innerRadius * innerRadius) * std::sin(2.0 * detail::Pi / around) *
         length;
}

/** The triangles t of `surface` with tags(t) == value (same vertex array, so the selection follows any change of
 * the vertices). */
inline TriangleSurface
SelectTriangles(const TriangleSurface & surface, const Eigen::VectorXi & tags, int value)
{
  TriangleSurface selected;
  selected.Vertices = surface.Vertices;
  selected.Triangles.resize((tags.array() == value).count(), 3);
  Eigen::Index next = 0;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    if (tags(t) == value)
    {
      selected.Triangles.row(next++) = surface.Triangles.row(t);
    }
  }
  return selected;
}

/** The cell array `name` of `surface` as integers (empty if absent). */
inline Eigen::VectorXi
IntegerCellArray(const TriangleSurface & surface, const std::string & name)
{
  for (const NamedArray & array : surface.CellData)
  {
    if (array.Name == name)
    {
      return array.Values.col(0).array().round().cast<int>();
    }
  }
  return {};
}

/** The same surface with the opposite orientation (normals flipped). */
inline TriangleSurface
Inverted(TriangleSurface surface)
{
  surface.Triangles.col(1).swap(surface.Triangles.col(2));
  return surface;
}

/** Total area of the triangles. */
inline double
SurfaceArea(const TriangleSurface & surface)
{
  double area = 0.0;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = surface.Vertices.row(surface.Triangles(t, 0)).transpose();
    const Eigen::Vector3d b = surface.Vertices.row(surface.Triangles(t, 1)).transpose();
    const Eigen::Vector3d c = surface.Vertices.row(surface.Triangles(t, 2)).transpose();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

/** Unit normal of triangle t (from its orientation). */
inline Eigen::Vector3d
TriangleNormal(const TriangleSurface & surface, Eigen::Index t)
{
  const Eigen::Vector3d a = surface.Vertices.row(surface.Triangles(t, 0)).transpose();
  const Eigen::Vector3d b = surface.Vertices.row(surface.Triangles(t, 1)).transpose();
  const Eigen::Vector3d c = surface.Vertices.row(surface.Triangles(t, 2)).transpose();
  return (b - a).cross(c - a).normalized();
}

/** TubeWall of each triangle of a surface lying on a MakeTube tube (e.g. the boundary of its tetrahedralization,
 * whose triangles subdivide the input's): ends have normals along z, the inner wall's normals point towards the
 * axis, the outer wall's away from it. */
inline Eigen::VectorXi
ClassifyTubeWalls(const TriangleSurface & surface)
{
  Eigen::VectorXi walls(surface.Triangles.rows());
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const Eigen::Vector3d normal = TriangleNormal(surface, t);
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c)
    {
      centroid += surface.Vertices.row(surface.Triangles(t, c)).transpose() / 3.0;
    }
    const Eigen::Vector3d radial = Eigen::Vector3d(centroid.x(), centroid.y(), 0.0).normalized();
    if (std::abs(normal.z()) > 0.99)
    {
      walls(t) = static_cast<int>(TubeWall::End);
    }
    else
    {
      walls(t) = static_cast<int>(normal.dot(radial) > 0.0 ? TubeWall::Outer : TubeWall::Inner);
    }
  }
  return walls;
}

} // namespace foldfree::testing
