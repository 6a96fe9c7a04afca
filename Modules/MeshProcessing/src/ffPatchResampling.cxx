#include "ffPatchResampling.h"

#include "ffDiskEmbedding.h"
#include "ffInputError.h"

#include <Eigen/Geometry>

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

namespace foldfree
{

namespace
{

void
CheckTriangles(const TriangleMatrix & triangles, Eigen::Index vertexCount, const std::string & context)
{
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int v = triangles(t, c);
      if (v < 0 || Eigen::Index(v) >= vertexCount)
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) +
                         ", out of range [0, " + std::to_string(vertexCount) + ")");
      }
    }
  }
}

template <typename TMatrix>
void
CheckFinite(const TMatrix & points, const std::string & what, const std::string & context)
{
  for (Eigen::Index r = 0; r < points.rows(); ++r)
  {
    if (!points.row(r).allFinite())
    {
      throw InputError(context + ": " + what + " row " + std::to_string(r) + " is not finite");
    }
  }
}

double
Cross(const Eigen::Vector2d & a, const Eigen::Vector2d & b)
{
  return a.x() * b.y() - a.y() * b.x();
}

/** A query point against one triangle: its distance to the triangle (0 inside), its smallest unclamped barycentric
 * coordinate (how deep inside; negative outside) and the barycentric coordinates of its nearest point on it. */
struct Candidate
{
  double Distance{ std::numeric_limits<double>::infinity() };
  double Depth{ -std::numeric_limits<double>::infinity() };
  Eigen::Vector3d Barycentric{ Eigen::Vector3d::Zero() };
};

Candidate
Evaluate(const Eigen::Vector2d & a, const Eigen::Vector2d & b, const Eigen::Vector2d & c, const Eigen::Vector2d & q)
{
  Candidate candidate;
  const Eigen::Vector2d e1 = b - a;
  const Eigen::Vector2d e2 = c - a;
  const double det = Cross(e1, e2);
  if (det != 0.0 && std::isfinite(det))
  {
    const Eigen::Vector2d r = q - a;
    const double b1 = Cross(r, e2) / det;
    const double b2 = Cross(e1, r) / det;
    candidate.Barycentric << 1.0 - b1 - b2, b1, b2;
    candidate.Depth = candidate.Barycentric.minCoeff();
    if (candidate.Depth >= 0.0)
    {
      candidate.Distance = 0.0;
      return candidate;
    }
  }
  // Outside (or degenerate): the nearest point is on one of the edges.
  const Eigen::Vector2d corners[3] = { a, b, c };
  for (int edge = 0; edge < 3; ++edge)
  {
    const int i = edge;
    const int j = (edge + 1) % 3;
    const Eigen::Vector2d d = corners[j] - corners[i];
    const double squared = d.squaredNorm();
    const double s = squared > 0.0 ? std::clamp((q - corners[i]).dot(d) / squared, 0.0, 1.0) : 0.0;
    const double distance = (corners[i] + s * d - q).norm();
    if (distance < candidate.Distance)
    {
      candidate.Distance = distance;
      Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
      barycentric(i) = 1.0 - s;
      barycentric(j) = s;
      if (!(det != 0.0 && std::isfinite(det)))
      {
        candidate.Depth = -distance;
      }
      candidate.Barycentric = barycentric;
    }
  }
  return candidate;
}

/** Better: inside beats outside; inside, deeper; outside, nearer. */
bool
Better(const Candidate & a, const Candidate & b)
{
  if (a.Distance == 0.0 && b.Distance == 0.0)
  {
    return a.Depth > b.Depth;
  }
  return a.Distance < b.Distance;
}

/** nanoflann's dataset interface over the triangles' centroids. */
struct CentroidCloud
{
  const PointMatrix<2> * Centroids{ nullptr };

  std::size_t
  kdtree_get_point_count() const
  {
    return std::size_t(Centroids->rows());
  }

  double
  kdtree_get_pt(std::size_t index, std::size_t dimension) const
  {
    return (*Centroids)(Eigen::Index(index), Eigen::Index(dimension));
  }

  template <class TBox>
  bool
  kdtree_get_bbox(TBox &) const
  {
    return false;
  }
};

using TreeIndex = std::uint32_t;
using CentroidTree =
  nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CentroidCloud>, CentroidCloud, 2, TreeIndex>;

/** The one boundary loop of a disk-like patch (ValidateDiskLikeMesh), after the index and coordinate checks. */
std::vector<int>
DiskBoundaryLoop(const PointMatrix<3> & vertices, const TriangleMatrix & triangles, const std::string & context)
{
  CheckTriangles(triangles, vertices.rows(), context);
  CheckFinite(vertices, "vertex", context);
  std::vector<std::vector<int>> loops = ValidateDiskLikeMesh(vertices, triangles, context);
  if (loops.size() != 1)
  {
    throw InputError(context + ": the patch has " + std::to_string(loops.size()) +
                     " boundary loops; a disk-like patch has exactly one");
  }
  return std::move(loops.front());
}

/** SolveMeanValueInterior (Parameterization), then every triangle must come out with positive area: a triangle with
 * all three vertices on one side of the square, or a ragged boundary, would be flat or flipped. */
void
EmbedInteriorAndCheck(const PointMatrix<3> & vertices,
                      const TriangleMatrix & triangles,
                      const std::vector<char> & fixed,
                      PointMatrix<2> & uv,
                      const std::string & context)
{
  SolveMeanValueInterior(vertices, triangles, fixed, uv, context);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    const Eigen::Vector2d a = uv.row(triangles(t, 0)).transpose();
    const double doubleArea = Cross(uv.row(triangles(t, 1)).transpose() - a, uv.row(triangles(t, 2)).transpose() - a);
    if (!(doubleArea > 0.0))
    {
      throw InputError(context + ": triangle " + std::to_string(t) + " is degenerate or flipped in the embedding");
    }
  }
}

} // namespace

PointMatrix<2>
EmbedPatchOnUnitSquare(const PointMatrix<3> & vertices,
                       const TriangleMatrix & triangles,
                       const std::array<int, 4> & corners)
{
  const std::string context = "EmbedPatchOnUnitSquare";
  const Eigen::Index n = vertices.rows();
  for (int k = 0; k < 4; ++k)
  {
    if (corners[std::size_t(k)] < 0 || Eigen::Index(corners[std::size_t(k)]) >= n)
    {
      throw InputError(context + ": corner " + std::to_string(k) + " is vertex " +
                       std::to_string(corners[std::size_t(k)]) + ", out of range [0, " + std::to_string(n) + ")");
    }
    for (int l = 0; l < k; ++l)
    {
      if (corners[std::size_t(k)] == corners[std::size_t(l)])
      {
        throw InputError(context + ": corners " + std::to_string(l) + " and " + std::to_string(k) +
                         " are the same vertex " + std::to_string(corners[std::size_t(k)]));
      }
    }
  }
  const std::vector<int> loop = DiskBoundaryLoop(vertices, triangles, context);

  // The boundary loop rotated to start at corner 0; the corners' positions along it must increase.
  const std::size_t length = loop.size();
  std::vector<int> position(std::size_t(n), -1);
  for (std::size_t k = 0; k < length; ++k)
  {
    position[std::size_t(loop[k])] = int(k);
  }
  std::array<std::size_t, 5> cornerAt{};
  for (int k = 0; k < 4; ++k)
  {
    const int p = position[std::size_t(corners[std::size_t(k)])];
    if (p < 0)
    {
      throw InputError(context + ": corner " + std::to_string(k) + " (vertex " +
                       std::to_string(corners[std::size_t(k)]) + ") is not on the patch boundary");
    }
    cornerAt[std::size_t(k)] = (std::size_t(p) + length - std::size_t(position[std::size_t(corners[0])])) % length;
  }
  cornerAt[4] = length;
  for (int k = 1; k < 4; ++k)
  {
    if (cornerAt[std::size_t(k)] <= cornerAt[std::size_t(k) - 1])
    {
      throw InputError(context + ": the corners are not in the order of the boundary loop (corner " +
                       std::to_string(k) + ", vertex " + std::to_string(corners[std::size_t(k)]) +
                       ", comes before corner " + std::to_string(k - 1) + " along the loop)");
    }
  }
  std::vector<int> rotated(length);
  for (std::size_t k = 0; k < length; ++k)
  {
    rotated[k] = loop[(k + std::size_t(position[std::size_t(corners[0])])) % length];
  }

  // Boundary on the square, side by side by arc length of the 3-D edges.
  PointMatrix<2> uv = PointMatrix<2>::Zero(n, 2);
  std::vector<char> fixed(std::size_t(n), 0);
  // For a boundary vertex, the sides (bit s for side s, from corner s to corner s + 1) it lies on.
  std::vector<unsigned> sides(std::size_t(n), 0u);
  const double square[5][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 }, { 0, 0 } };
  for (std::size_t side = 0; side < 4; ++side)
  {
    const std::size_t begin = cornerAt[side];
    const std::size_t end = cornerAt[side + 1];
    std::vector<double> arc(end - begin + 1, 0.0);
    for (std::size_t k = begin; k < end; ++k)
    {
      arc[k - begin + 1] = arc[k - begin] + (vertices.row(rotated[(k + 1) % length]) - vertices.row(rotated[k])).norm();
    }
    if (!(arc.back() > 0.0))
    {
      throw InputError(context + ": the boundary between corners " + std::to_string(side) + " and " +
                       std::to_string((side + 1) % 4) + " has zero length");
    }
    for (std::size_t k = begin; k <= end; ++k)
    {
      const int v = rotated[k % length];
      sides[std::size_t(v)] |= 1u << side;
      if (k == end)
      {
        continue; // the next side's first vertex, placed there
      }
      const double s = k == begin ? 0.0 : arc[k - begin] / arc.back();
      uv(v, 0) = square[side][0] + s * (square[side + 1][0] - square[side][0]);
      uv(v, 1) = square[side][1] + s * (square[side + 1][1] - square[side][1]);
      fixed[std::size_t(v)] = 1;
    }
  }

  // An edge between two vertices of one side that is not a boundary edge would squash the triangles between it and
  // the side to zero area.
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      const int i = triangles(t, c);
      const int j = triangles(t, (c + 1) % 3);
      if ((sides[std::size_t(i)] & sides[std::size_t(j)]) == 0u)
      {
        continue;
      }
      const int li = position[std::size_t(i)];
      const int lj = position[std::size_t(j)];
      const bool boundaryEdge =
        std::size_t(lj) == (std::size_t(li) + 1) % length || std::size_t(li) == (std::size_t(lj) + 1) % length;
      if (!boundaryEdge)
      {
        throw InputError(context + ": triangle " + std::to_string(t) + " has the interior edge (" + std::to_string(i) +
                         ", " + std::to_string(j) +
                         ") between two vertices of one side of the square; it would be degenerate (choose other "
                         "corners)");
      }
    }
  }

  EmbedInteriorAndCheck(vertices, triangles, fixed, uv, context);
  return uv;
}

PointMatrix<2>
EmbedPatchWithBoundary(const PointMatrix<3> & vertices,
                       const TriangleMatrix & triangles,
                       const PointMatrix<2> & boundary)
{
  const std::string context = "EmbedPatchWithBoundary";
  const Eigen::Index n = vertices.rows();
  if (boundary.rows() != n)
  {
    throw InputError(context + ": " + std::to_string(boundary.rows()) + " boundary rows for " + std::to_string(n) +
                     " vertices");
  }
  const std::vector<int> loop = DiskBoundaryLoop(vertices, triangles, context);
  PointMatrix<2> uv = PointMatrix<2>::Zero(n, 2);
  std::vector<char> fixed(std::size_t(n), 0);
  for (const int v : loop)
  {
    if (!boundary.row(v).allFinite())
    {
      throw InputError(context + ": boundary vertex " + std::to_string(v) + " has a non-finite position");
    }
    uv.row(v) = boundary.row(v);
    fixed[std::size_t(v)] = 1;
  }
  EmbedInteriorAndCheck(vertices, triangles, fixed, uv, context);
  return uv;
}

std::vector<PointLocation>
LocatePoints(const PointMatrix<2> & uv, const TriangleMatrix & triangles, const PointMatrix<2> & queries)
{
  const std::string context = "LocatePoints";
  if (triangles.rows() == 0)
  {
    throw InputError(context + ": the mesh has no triangles");
  }
  CheckTriangles(triangles, uv.rows(), context);
  CheckFinite(uv, "uv", context);
  CheckFinite(queries, "query", context);

  const Eigen::Index triangleCount = triangles.rows();
  PointMatrix<2> centroids(triangleCount, 2);
  double reach = 0.0; // the largest centroid-to-vertex distance: a containing triangle's centroid is this near
  Eigen::RowVector2d lower = uv.row(triangles(0, 0));
  Eigen::RowVector2d upper = lower;
  for (Eigen::Index t = 0; t < triangleCount; ++t)
  {
    centroids.row(t) = (uv.row(triangles(t, 0)) + uv.row(triangles(t, 1)) + uv.row(triangles(t, 2))) / 3.0;
    for (int c = 0; c < 3; ++c)
    {
      reach = std::max(reach, (uv.row(triangles(t, c)) - centroids.row(t)).norm());
      lower = lower.cwiseMin(uv.row(triangles(t, c)));
      upper = upper.cwiseMax(uv.row(triangles(t, c)));
    }
  }
  const double tolerance = 1e-9 * (upper - lower).norm();
  const double searchRadius = reach + tolerance;

  CentroidCloud cloud;
  cloud.Centroids = &centroids;
  CentroidTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  std::vector<PointLocation> locations(std::size_t(queries.rows()));
  std::vector<Eigen::Index> visited(std::size_t(triangleCount), -1);
  std::vector<TreeIndex> indices;
  std::vector<double> squaredDistances;
  for (Eigen::Index q = 0; q < queries.rows(); ++q)
  {
    const Eigen::Vector2d query = queries.row(q).transpose();
    const double point[2] = { query.x(), query.y() };
    Candidate best;
    int bestTriangle = -1;
    std::size_t k = std::min<std::size_t>(8, std::size_t(triangleCount));
    while (true)
    {
      indices.resize(k);
      squaredDistances.resize(k);
      const std::size_t found = tree.knnSearch(point, k, indices.data(), squaredDistances.data());
      for (std::size_t r = 0; r < found; ++r)
      {
        const Eigen::Index t = Eigen::Index(indices[r]);
        if (visited[std::size_t(t)] == q)
        {
          continue;
        }
        visited[std::size_t(t)] = q;
        const Candidate candidate = Evaluate(uv.row(triangles(t, 0)).transpose(),
                                             uv.row(triangles(t, 1)).transpose(),
                                             uv.row(triangles(t, 2)).transpose(),
                                             query);
        if (bestTriangle < 0 || Better(candidate, best))
        {
          best = candidate;
          bestTriangle = int(t);
        }
      }
      const bool exhausted = found < k || k >= std::size_t(triangleCount) ||
                             (found > 0 && std::sqrt(squaredDistances[found - 1]) > searchRadius);
      if (best.Distance == 0.0 || exhausted)
      {
        break;
      }
      k = std::min(2 * k, std::size_t(triangleCount));
    }
    PointLocation & location = locations[std::size_t(q)];
    if (bestTriangle >= 0 && best.Distance <= tolerance)
    {
      location.Triangle = bestTriangle;
      location.Barycentric = best.Barycentric.cwiseMax(0.0).cwiseMin(1.0);
    }
  }
  return locations;
}

PointMatrix<3>
ResamplePatch(const PointMatrix<3> & sourceVertices3D,
              const PointMatrix<2> & sourceUV,
              const TriangleMatrix & sourceTriangles,
              const PointMatrix<2> & targetUV)
{
  const std::string context = "ResamplePatch";
  if (sourceVertices3D.rows() != sourceUV.rows())
  {
    throw InputError(context + ": the source has " + std::to_string(sourceVertices3D.rows()) + " 3-D vertices but " +
                     std::to_string(sourceUV.rows()) + " uv rows");
  }
  CheckFinite(sourceVertices3D, "source vertex", context);
  const std::vector<PointLocation> locations = LocatePoints(sourceUV, sourceTriangles, targetUV);
  PointMatrix<3> resampled(targetUV.rows(), 3);
  for (Eigen::Index v = 0; v < targetUV.rows(); ++v)
  {
    const PointLocation & location = locations[std::size_t(v)];
    if (location.Triangle < 0)
    {
      throw InputError(context + ": target vertex " + std::to_string(v) + " at (" + std::to_string(targetUV(v, 0)) +
                       ", " + std::to_string(targetUV(v, 1)) + ") is outside the source parameterization");
    }
    resampled.row(v) = location.Barycentric(0) * sourceVertices3D.row(sourceTriangles(location.Triangle, 0)) +
                       location.Barycentric(1) * sourceVertices3D.row(sourceTriangles(location.Triangle, 1)) +
                       location.Barycentric(2) * sourceVertices3D.row(sourceTriangles(location.Triangle, 2));
  }
  return resampled;
}

} // namespace foldfree
