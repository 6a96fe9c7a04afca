#pragma once

#include "ffTriangleSurface.h"

#include <Eigen/Geometry>

#include <cmath>
#include <random>

/** Surfaces with known answers, built in memory for the Visualization tests. */
namespace foldfree::testing
{

constexpr double Pi = 3.14159265358979323846;

/** The axis-aligned cube [corner, corner + side]^3: 8 vertices (index x + 2y + 4z), 12 triangles with outward
 * normals. */
inline TriangleSurface
Cube(double side = 1.0, const Eigen::Vector3d & corner = Eigen::Vector3d::Zero())
{
  TriangleSurface cube;
  cube.Vertices.resize(8, 3);
  for (int v = 0; v < 8; ++v)
  {
    cube.Vertices.row(v) = (corner + side * Eigen::Vector3d(v & 1, (v >> 1) & 1, (v >> 2) & 1)).transpose();
  }
  cube.Triangles.resize(12, 3);
  cube.Triangles << 0, 2, 1, 1, 2, 3, // z = 0
    4, 5, 6, 5, 7, 6,                 // z = 1
    0, 1, 4, 1, 5, 4,                 // y = 0
    2, 6, 3, 3, 6, 7,                 // y = 1
    0, 4, 2, 2, 4, 6,                 // x = 0
    1, 3, 5, 3, 7, 5;                 // x = 1
  return cube;
}

/** A latitude-longitude sphere: two poles and rings - 1 rings of `segments` vertices; outward normals. */
inline TriangleSurface
UVSphere(int rings, int segments, double radius = 1.0, const Eigen::Vector3d & centre = Eigen::Vector3d::Zero())
{
  TriangleSurface sphere;
  const int ringVertices = (rings - 1) * segments;
  sphere.Vertices.resize(ringVertices + 2, 3);
  sphere.Vertices.row(0) = (centre + Eigen::Vector3d(0, 0, radius)).transpose();
  for (int k = 1; k < rings; ++k)
  {
    const double theta = Pi * k / rings;
    for (int j = 0; j < segments; ++j)
    {
      const double phi = 2.0 * Pi * j / segments;
      sphere.Vertices.row(1 + (k - 1) * segments + j) =
        (centre +
         radius * Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)))
          .transpose();
    }
  }
  const int south = ringVertices + 1;
  sphere.Vertices.row(south) = (centre + Eigen::Vector3d(0, 0, -radius)).transpose();
  const auto ring = [segments](int k, int j) { return 1 + (k - 1) * segments + (j % segments); };
  sphere.Triangles.resize(2 * segments * (rings - 1), 3);
  int t = 0;
  for (int j = 0; j < segments; ++j)
  {
    sphere.Triangles.row(t++) << 0, ring(1, j), ring(1, j + 1);
    sphere.Triangles.row(t++) << south, ring(rings - 1, j + 1), ring(rings - 1, j);
  }
  for (int k = 1; k + 1 < rings; ++k)
  {
    for (int j = 0; j < segments; ++j)
    {
      sphere.Triangles.row(t++) << ring(k, j), ring(k + 1, j), ring(k + 1, j + 1);
      sphere.Triangles.row(t++) << ring(k, j), ring(k + 1, j + 1), ring(k, j + 1);
    }
  }
  return sphere;
}

/** A torus around the z axis (major radius R, minor radius r), n by m vertices, outward normals; genus 1. */
inline TriangleSurface
Torus(int n, int m, double majorRadius, double minorRadius)
{
  TriangleSurface torus;
  torus.Vertices.resize(n * m, 3);
  const auto index = [n, m](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < m; ++j)
    {
      const double u = 2.0 * Pi * i / n;
      const double v = 2.0 * Pi * j / m;
      torus.Vertices.row(index(i, j)) << (majorRadius + minorRadius * std::cos(v)) * std::cos(u),
        (majorRadius + minorRadius * std::cos(v)) * std::sin(u), minorRadius * std::sin(v);
    }
  }
  torus.Triangles.resize(2 * n * m, 3);
  int t = 0;
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < m; ++j)
    {
      torus.Triangles.row(t++) << index(i, j), index(i + 1, j), index(i, j + 1);
      torus.Triangles.row(t++) << index(i + 1, j), index(i + 1, j + 1), index(i, j + 1);
    }
  }
  return torus;
}

/** Both surfaces in one (the vertices of `b` after those of `a`), without arrays. */
inline TriangleSurface
Merge(const TriangleSurface & a, const TriangleSurface & b)
{
  TriangleSurface both;
  both.Vertices.resize(a.Vertices.rows() + b.Vertices.rows(), 3);
  both.Vertices << a.Vertices, b.Vertices;
  both.Triangles.resize(a.Triangles.rows() + b.Triangles.rows(), 3);
  both.Triangles << a.Triangles, (b.Triangles.array() + static_cast<int>(a.Vertices.rows())).matrix();
  return both;
}

/** The same surface with every triangle reversed. */
inline TriangleSurface
Inverted(TriangleSurface surface)
{
  surface.Triangles.col(1).swap(surface.Triangles.col(2));
  return surface;
}

/** Every vertex moved by a uniform random offset in [-amplitude, amplitude]^3 (fixed seed). */
inline TriangleSurface
Jittered(TriangleSurface surface, double amplitude, unsigned seed)
{
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> offset(-amplitude, amplitude);
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    for (int d = 0; d < 3; ++d)
    {
      surface.Vertices(v, d) += offset(generator);
    }
  }
  return surface;
}

inline double
SurfaceArea(const TriangleSurface & surface)
{
  double area = 0.0;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const Eigen::Vector3d a = surface.Vertices.row(surface.Triangles(t, 0));
    const Eigen::Vector3d b = surface.Vertices.row(surface.Triangles(t, 1));
    const Eigen::Vector3d c = surface.Vertices.row(surface.Triangles(t, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

} // namespace foldfree::testing
