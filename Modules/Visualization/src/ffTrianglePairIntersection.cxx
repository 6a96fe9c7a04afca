#include "ffTrianglePairIntersection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace foldfree::detail
{

namespace
{

using Vector = Eigen::Vector3d;

/** True when the projections of the two point sets onto `axis` are more than `tolerance` apart. A zero (or NaN) axis
 * proves nothing. The axis need not be exact: any direction that shows a gap proves the sets that far apart, so axes
 * from nearly parallel edges are harmless. */
template <std::size_t VA, std::size_t VB>
bool
SeparatedAlong(const std::array<Vector, VA> & a,
               const std::array<Vector, VB> & b,
               const Vector & axis,
               double tolerance)
{
  const double length = axis.norm();
  if (!(length > 0.0))
  {
    return false;
  }
  double minA = std::numeric_limits<double>::infinity();
  double maxA = -minA;
  for (const Vector & p : a)
  {
    const double s = axis.dot(p);
    minA = std::min(minA, s);
    maxA = std::max(maxA, s);
  }
  double minB = std::numeric_limits<double>::infinity();
  double maxB = -minB;
  for (const Vector & p : b)
  {
    const double s = axis.dot(p);
    minB = std::min(minB, s);
    maxB = std::max(maxB, s);
  }
  const double gap = tolerance * length;
  return minB - maxA > gap || minA - maxB > gap;
}

} // namespace

double
IntersectionTolerance(const Eigen::AlignedBox3d & bounds)
{
  if (bounds.isEmpty())
  {
    return 0.0;
  }
  return 1e-8 * bounds.diagonal().norm();
}

bool
TrianglesIntersect(const Triangle3 & aIn, const Triangle3 & bIn, double tolerance)
{
  // Relative to one corner, so that rounding scales with the triangles' size, not with their distance from the origin.
  const Vector origin = aIn[0];
  const std::array<Vector, 3> a{ aIn[0] - origin, aIn[1] - origin, aIn[2] - origin };
  const std::array<Vector, 3> b{ bIn[0] - origin, bIn[1] - origin, bIn[2] - origin };
  const std::array<Vector, 3> edgesA{ a[1] - a[0], a[2] - a[1], a[0] - a[2] };
  const std::array<Vector, 3> edgesB{ b[1] - b[0], b[2] - b[1], b[0] - b[2] };
  const Vector normalA = edgesA[0].cross(edgesA[1]);
  const Vector normalB = edgesB[0].cross(edgesB[1]);
  // The planes first: they reject most pairs that a bounding-box grid proposes.
  if (SeparatedAlong(a, b, normalA, tolerance) || SeparatedAlong(a, b, normalB, tolerance))
  {
    return false;
  }
  for (const Vector & edgeA : edgesA)
  {
    for (const Vector & edgeB : edgesB)
    {
      if (SeparatedAlong(a, b, edgeA.cross(edgeB), tolerance))
      {
        return false;
      }
    }
  }
  // Coplanar (or degenerate) pairs are separated, if at all, by a line in the plane perpendicular to an edge.
  for (const Vector * normal : { &normalA, &normalB })
  {
    for (const auto * edges : { &edgesA, &edgesB })
    {
      for (const Vector & edge : *edges)
      {
        if (SeparatedAlong(a, b, normal->cross(edge), tolerance))
        {
          return false;
        }
      }
    }
  }
  return true;
}

bool
SegmentIntersectsTriangle(const Vector & p, const Vector & q, const Triangle3 & tIn, double tolerance)
{
  const Vector origin = tIn[0];
  const std::array<Vector, 2> s{ p - origin, q - origin };
  const std::array<Vector, 3> t{ tIn[0] - origin, tIn[1] - origin, tIn[2] - origin };
  const Vector direction = s[1] - s[0];
  const std::array<Vector, 3> edges{ t[1] - t[0], t[2] - t[1], t[0] - t[2] };
  const Vector normal = edges[0].cross(edges[1]);
  if (SeparatedAlong(s, t, normal, tolerance))
  {
    return false;
  }
  for (const Vector & edge : edges)
  {
    if (SeparatedAlong(s, t, direction.cross(edge), tolerance) || SeparatedAlong(s, t, normal.cross(edge), tolerance))
    {
      return false;
    }
  }
  return !SeparatedAlong(s, t, normal.cross(direction), tolerance);
}

bool
SurfaceTrianglesIntersect(const TriangleSurface & surface, Eigen::Index i, Eigen::Index j, double tolerance)
{
  const auto cornersI = surface.Triangles.row(i);
  const auto cornersJ = surface.Triangles.row(j);
  int shared = 0;
  // For each corner of i (j): whether the other triangle has it, and the last shared corner found.
  std::array<bool, 3> sharedI{ false, false, false };
  std::array<bool, 3> sharedJ{ false, false, false };
  int lastI = -1;
  int lastJ = -1;
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      if (cornersI(a) == cornersJ(b))
      {
        ++shared;
        sharedI[a] = true;
        sharedJ[b] = true;
        lastI = a;
        lastJ = b;
      }
    }
  }
  const Triangle3 triangleI = TriangleCorners(surface, i);
  const Triangle3 triangleJ = TriangleCorners(surface, j);
  switch (shared)
  {
    case 0:
      return TrianglesIntersect(triangleI, triangleJ, tolerance);
    case 1:
      return SegmentIntersectsTriangle(triangleI[(lastI + 1) % 3], triangleI[(lastI + 2) % 3], triangleJ, tolerance) ||
             SegmentIntersectsTriangle(triangleJ[(lastJ + 1) % 3], triangleJ[(lastJ + 2) % 3], triangleI, tolerance);
    case 2:
    {
      const int apexI = static_cast<int>(std::find(sharedI.begin(), sharedI.end(), false) - sharedI.begin());
      const int apexJ = static_cast<int>(std::find(sharedJ.begin(), sharedJ.end(), false) - sharedJ.begin());
      const Vector u = triangleI[(apexI + 1) % 3];
      const Vector edge = triangleI[(apexI + 2) % 3] - u;
      const Vector toApexI = triangleI[apexI] - u;
      const Vector toApexJ = triangleJ[apexJ] - u;
      const Vector normalI = edge.cross(toApexI);
      const Vector normalJ = edge.cross(toApexJ);
      const double normI = normalI.norm();
      const double normJ = normalJ.norm();
      if (!(normI > 0.0) || !(normJ > 0.0))
      {
        return false;
      }
      const bool coplanar =
        std::abs(normalI.dot(toApexJ)) <= tolerance * normI && std::abs(normalJ.dot(toApexI)) <= tolerance * normJ;
      // Same side of the edge: the apexes' components perpendicular to the edge point the same way.
      const double edgeLength2 = edge.squaredNorm();
      const Vector perpendicularI = toApexI - edge * (edge.dot(toApexI) / edgeLength2);
      const Vector perpendicularJ = toApexJ - edge * (edge.dot(toApexJ) / edgeLength2);
      return coplanar && perpendicularI.dot(perpendicularJ) > 0.0;
    }
    default:
      return true;
  }
}

} // namespace foldfree::detail
