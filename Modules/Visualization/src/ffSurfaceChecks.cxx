#include "ffSurfaceChecks.h"
#include "ffInputError.h"
#include "ffSurfaceValidation.h"
#include "ffTrianglePairIntersection.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace foldfree
{

namespace
{

using detail::HasRepeatedCorner;
using detail::Triangle3;
using Box = Eigen::AlignedBox3d;

constexpr std::size_t MaximumExamples = 10;
constexpr double Pi = 3.14159265358979323846;

Box
SurfaceBounds(const TriangleSurface & surface)
{
  Box bounds;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      bounds.extend(surface.Vertices.row(surface.Triangles(t, c)).transpose());
    }
  }
  return bounds;
}

std::vector<Box>
TriangleBoxes(const TriangleSurface & surface, double margin)
{
  std::vector<Box> boxes(static_cast<std::size_t>(surface.Triangles.rows()));
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    Box & box = boxes[static_cast<std::size_t>(t)];
    for (int c = 0; c < 3; ++c)
    {
      box.extend(surface.Vertices.row(surface.Triangles(t, c)).transpose());
    }
    box.min().array() -= margin;
    box.max().array() += margin;
  }
  return boxes;
}

/** \class BoxGrid
 * \brief A uniform grid over `domain` whose cells list the boxes that overlap them. A pair of overlapping boxes is
 * visited in every cell both cover; OwnsPair() picks one of them (the cell of the lower corner of their intersection),
 * so that each pair is tested once without a set of visited pairs.
 */
class BoxGrid
{
public:
  BoxGrid(const Box & domain, double meanBoxExtent, std::size_t boxCount) : m_Origin(domain.min())
  {
    const Eigen::Vector3d extent = domain.sizes();
    // Cells about the size of a triangle keep a few triangles per cell; the cap bounds memory for sparse surfaces
    // (a few long triangles across a large empty box).
    double cellSize = std::max(meanBoxExtent, 1e-12 * extent.maxCoeff());
    const double maximumCells = 8.0 * static_cast<double>(boxCount) + 64.0;
    for (;;)
    {
      double cells = 1.0;
      for (int d = 0; d < 3; ++d)
      {
        cells *= std::max(1.0, std::ceil(extent(d) / cellSize));
      }
      if (cells <= maximumCells || !(cellSize > 0.0))
      {
        break;
      }
      cellSize *= 1.25;
    }
    m_InverseCellSize = cellSize > 0.0 ? 1.0 / cellSize : 0.0;
    for (int d = 0; d < 3; ++d)
    {
      m_Dimensions[d] = static_cast<int>(std::max(1.0, std::ceil(extent(d) * m_InverseCellSize)));
    }
    m_Start.assign(static_cast<std::size_t>(m_Dimensions[0]) * m_Dimensions[1] * m_Dimensions[2] + 1, 0);
  }

  /** Fills the cells with the boxes for which `use` is true, in index order (two passes: count, then place). */
  template <typename TUse>
  void
  Insert(const std::vector<Box> & boxes, TUse use)
  {
    for (std::size_t b = 0; b < boxes.size(); ++b)
    {
      if (use(b))
      {
        ForEachCell(boxes[b], [this](std::size_t cell) { ++m_Start[cell + 1]; });
      }
    }
    std::partial_sum(m_Start.begin(), m_Start.end(), m_Start.begin());
    m_Items.resize(m_Start.back());
    std::vector<std::size_t> next(m_Start.begin(), m_Start.end() - 1);
    for (std::size_t b = 0; b < boxes.size(); ++b)
    {
      if (use(b))
      {
        ForEachCell(boxes[b], [&](std::size_t cell) { m_Items[next[cell]++] = static_cast<int>(b); });
      }
    }
  }

  std::size_t
  CellCount() const
  {
    return m_Start.size() - 1;
  }

  const int *
  CellBegin(std::size_t cell) const
  {
    return m_Items.data() + m_Start[cell];
  }

  const int *
  CellEnd(std::size_t cell) const
  {
    return m_Items.data() + m_Start[cell + 1];
  }

  template <typename TFunction>
  void
  ForEachCell(const Box & box, TFunction function) const
  {
    const std::array<int, 3> low = CellIndex(box.min());
    const std::array<int, 3> high = CellIndex(box.max());
    for (int k = low[2]; k <= high[2]; ++k)
    {
      for (int j = low[1]; j <= high[1]; ++j)
      {
        for (int i = low[0]; i <= high[0]; ++i)
        {
          function(Linear({ i, j, k }));
        }
      }
    }
  }

  /** Whether `cell` is the one cell in which the overlapping boxes a and b are tested. */
  bool
  OwnsPair(std::size_t cell, const Box & a, const Box & b) const
  {
    return Linear(CellIndex(a.min().cwiseMax(b.min()))) == cell;
  }

private:
  std::array<int, 3>
  CellIndex(const Eigen::Vector3d & point) const
  {
    std::array<int, 3> index{};
    for (int d = 0; d < 3; ++d)
    {
      const double position = std::floor((point(d) - m_Origin(d)) * m_InverseCellSize);
      index[d] = static_cast<int>(std::clamp(position, 0.0, static_cast<double>(m_Dimensions[d] - 1)));
    }
    return index;
  }

  std::size_t
  Linear(const std::array<int, 3> & index) const
  {
    return static_cast<std::size_t>(index[0]) +
           static_cast<std::size_t>(m_Dimensions[0]) *
             (static_cast<std::size_t>(index[1]) + static_cast<std::size_t>(m_Dimensions[1]) * index[2]);
  }

  Eigen::Vector3d m_Origin;
  double m_InverseCellSize{ 0.0 };
  std::array<int, 3> m_Dimensions{ { 1, 1, 1 } };
  std::vector<std::size_t> m_Start;
  std::vector<int> m_Items;
};

double
MeanExtent(const std::vector<Box> & boxes, double margin)
{
  if (boxes.empty())
  {
    return 0.0;
  }
  double sum = 0.0;
  for (const Box & box : boxes)
  {
    sum += box.sizes().maxCoeff() - 2.0 * margin;
  }
  return sum / static_cast<double>(boxes.size());
}

Eigen::Index
CountSelfIntersections(const TriangleSurface & surface, std::vector<std::pair<Eigen::Index, Eigen::Index>> & examples)
{
  examples.clear();
  const Eigen::Index triangleCount = surface.Triangles.rows();
  if (triangleCount < 2)
  {
    return 0;
  }
  const double tolerance = detail::IntersectionTolerance(SurfaceBounds(surface));
  const std::vector<Box> boxes = TriangleBoxes(surface, tolerance);
  Box domain;
  for (const Box & box : boxes)
  {
    domain.extend(box);
  }
  BoxGrid grid(domain, MeanExtent(boxes, tolerance), boxes.size());
  grid.Insert(boxes, [&](std::size_t t) { return !HasRepeatedCorner(surface, static_cast<Eigen::Index>(t)); });

  Eigen::Index count = 0;
  for (std::size_t cell = 0; cell < grid.CellCount(); ++cell)
  {
    for (const int * first = grid.CellBegin(cell); first != grid.CellEnd(cell); ++first)
    {
      const Box & boxI = boxes[static_cast<std::size_t>(*first)];
      for (const int * second = first + 1; second != grid.CellEnd(cell); ++second)
      {
        const Box & boxJ = boxes[static_cast<std::size_t>(*second)];
        if (!boxI.intersects(boxJ) || !grid.OwnsPair(cell, boxI, boxJ))
        {
          continue;
        }
        if (detail::SurfaceTrianglesIntersect(surface, *first, *second, tolerance))
        {
          ++count;
          if (examples.size() < MaximumExamples)
          {
            examples.emplace_back(std::min(*first, *second), std::max(*first, *second));
          }
        }
      }
    }
  }
  std::sort(examples.begin(), examples.end());
  return count;
}

} // namespace

int
TriangleComponents(const TriangleSurface & surface, Eigen::VectorXi & components)
{
  detail::ValidateSurfaceGeometry(surface, "TriangleComponents");
  // Union-find over the vertices; the triangles then take the component of their first corner.
  std::vector<int> parent(static_cast<std::size_t>(surface.Vertices.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](int v)
  {
    while (parent[static_cast<std::size_t>(v)] != v)
    {
      int & up = parent[static_cast<std::size_t>(v)];
      up = parent[static_cast<std::size_t>(up)];
      v = up;
    }
    return v;
  };
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const int root = find(surface.Triangles(t, 0));
    for (int c = 1; c < 3; ++c)
    {
      const int other = find(surface.Triangles(t, c));
      if (other != root)
      {
        parent[static_cast<std::size_t>(other)] = root;
      }
    }
  }
  // Numbered in the order of their first triangle, so that the numbering does not depend on vertex order.
  std::vector<int> number(parent.size(), -1);
  int count = 0;
  components.resize(surface.Triangles.rows());
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    int & component = number[static_cast<std::size_t>(find(surface.Triangles(t, 0)))];
    if (component < 0)
    {
      component = count++;
    }
    components(t) = component;
  }
  return count;
}

TriangleSurface
ExtractComponent(const TriangleSurface & surface, const Eigen::VectorXi & components, int component)
{
  detail::ValidateSurfaceGeometry(surface, "ExtractComponent");
  if (components.size() != surface.Triangles.rows())
  {
    throw InputError("ExtractComponent: " + std::to_string(components.size()) + " component indices for " +
                     std::to_string(surface.Triangles.rows()) + " triangles");
  }
  std::vector<int> newIndex(static_cast<std::size_t>(surface.Vertices.rows()), -1);
  Eigen::Index triangleCount = 0;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    if (components(t) == component)
    {
      ++triangleCount;
      for (int c = 0; c < 3; ++c)
      {
        newIndex[static_cast<std::size_t>(surface.Triangles(t, c))] = 0;
      }
    }
  }
  if (triangleCount == 0)
  {
    throw InputError("ExtractComponent: no triangle has component " + std::to_string(component));
  }
  // Kept vertices stay in their original order.
  int vertexCount = 0;
  for (int & index : newIndex)
  {
    if (index == 0)
    {
      index = vertexCount++;
    }
  }
  TriangleSurface part;
  part.Vertices.resize(vertexCount, 3);
  for (std::size_t v = 0; v < newIndex.size(); ++v)
  {
    if (newIndex[v] >= 0)
    {
      part.Vertices.row(newIndex[v]) = surface.Vertices.row(static_cast<Eigen::Index>(v));
    }
  }
  part.Triangles.resize(triangleCount, 3);
  Eigen::Index row = 0;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    if (components(t) == component)
    {
      for (int c = 0; c < 3; ++c)
      {
        part.Triangles(row, c) = newIndex[static_cast<std::size_t>(surface.Triangles(t, c))];
      }
      ++row;
    }
  }
  return part;
}

SurfaceCheckReport
CheckSurface(const TriangleSurface & surface, bool findSelfIntersections)
{
  detail::ValidateSurfaceGeometry(surface, "CheckSurface");
  SurfaceCheckReport report;
  report.Vertices = surface.Vertices.rows();
  report.Triangles = surface.Triangles.rows();

  // Every directed edge as (undirected key, +1 if it runs from the lower to the higher index, else -1); sorting the
  // keys groups the triangles of each edge.
  std::vector<std::pair<std::uint64_t, int>> halfEdges;
  halfEdges.reserve(static_cast<std::size_t>(3 * report.Triangles));
  std::vector<bool> referenced(static_cast<std::size_t>(report.Vertices), false);
  for (Eigen::Index t = 0; t < report.Triangles; ++t)
  {
    double longestEdge2 = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      const int from = surface.Triangles(t, c);
      const int to = surface.Triangles(t, (c + 1) % 3);
      referenced[static_cast<std::size_t>(from)] = true;
      longestEdge2 = std::max(longestEdge2, (surface.Vertices.row(to) - surface.Vertices.row(from)).squaredNorm());
      if (from != to)
      {
        const auto low = static_cast<std::uint64_t>(std::min(from, to));
        const auto high = static_cast<std::uint64_t>(std::max(from, to));
        halfEdges.emplace_back((low << 32) | high, from < to ? 1 : -1);
      }
    }
    const Triangle3 corners = detail::TriangleCorners(surface, t);
    // Zero area relative to the triangle's own size: its height is below 1e-12 of its longest edge.
    const double doubleArea = (corners[1] - corners[0]).cross(corners[2] - corners[0]).norm();
    if (HasRepeatedCorner(surface, t) || doubleArea <= 1e-12 * longestEdge2)
    {
      ++report.DegenerateTriangles;
    }
  }
  std::sort(halfEdges.begin(), halfEdges.end());
  bool consistent = true;
  for (std::size_t first = 0; first < halfEdges.size();)
  {
    std::size_t last = first;
    int direction = 0;
    while (last < halfEdges.size() && halfEdges[last].first == halfEdges[first].first)
    {
      direction += halfEdges[last].second;
      ++last;
    }
    const std::size_t triangles = last - first;
    ++report.Edges;
    if (triangles == 1)
    {
      ++report.BoundaryEdges;
    }
    else if (triangles >= 3)
    {
      ++report.NonManifoldEdges;
    }
    else if (direction != 0)
    {
      consistent = false;
    }
    first = last;
  }
  const auto referencedCount = static_cast<long>(std::count(referenced.begin(), referenced.end(), true));
  report.EulerCharacteristic = referencedCount - static_cast<long>(report.Edges) + static_cast<long>(report.Triangles);
  Eigen::VectorXi components;
  report.Components = TriangleComponents(surface, components);
  report.Closed = report.Triangles > 0 && report.BoundaryEdges == 0 && report.NonManifoldEdges == 0;
  report.ConsistentlyOriented = report.Triangles > 0 && consistent;
  if (findSelfIntersections)
  {
    report.SelfIntersectingPairs = CountSelfIntersections(surface, report.SelfIntersectionExamples);
  }
  return report;
}

double
SignedVolume(const TriangleSurface & surface)
{
  detail::ValidateSurfaceGeometry(surface, "SignedVolume");
  const Box bounds = SurfaceBounds(surface);
  if (bounds.isEmpty())
  {
    return 0.0;
  }
  // Tetrahedra from the box centre rather than the origin: the same sum for a closed surface, with less cancellation
  // for a surface far from the origin.
  const Eigen::Vector3d centre = bounds.center();
  double sixTimesVolume = 0.0;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const Triangle3 corners = detail::TriangleCorners(surface, t);
    sixTimesVolume += (corners[0] - centre).dot((corners[1] - centre).cross(corners[2] - centre));
  }
  return sixTimesVolume / 6.0;
}

double
WindingNumber(const TriangleSurface & surface, const Eigen::Vector3d & point)
{
  detail::ValidateSurfaceGeometry(surface, "WindingNumber");
  if (!point.allFinite())
  {
    throw InputError("WindingNumber: the point has a non-finite coordinate");
  }
  // Van Oosterom and Strackee (1983): tan(omega / 2) = a.(b x c) / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|),
  // with atan2 giving the signed solid angle omega of each triangle seen from the point in (-2 pi, 2 pi).
  double solidAngle = 0.0;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    const Triangle3 corners = detail::TriangleCorners(surface, t);
    const Eigen::Vector3d a = corners[0] - point;
    const Eigen::Vector3d b = corners[1] - point;
    const Eigen::Vector3d c = corners[2] - point;
    const double la = a.norm();
    const double lb = b.norm();
    const double lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    solidAngle += 2.0 * std::atan2(numerator, denominator);
  }
  return solidAngle / (4.0 * Pi);
}

Eigen::Index
CountIntersectingTrianglePairs(const TriangleSurface & a, const TriangleSurface & b)
{
  detail::ValidateSurfaceGeometry(a, "CountIntersectingTrianglePairs (first surface)");
  detail::ValidateSurfaceGeometry(b, "CountIntersectingTrianglePairs (second surface)");
  Box bounds = SurfaceBounds(a);
  bounds.extend(SurfaceBounds(b));
  const double tolerance = detail::IntersectionTolerance(bounds);
  const std::vector<Box> boxesA = TriangleBoxes(a, tolerance);
  const std::vector<Box> boxesB = TriangleBoxes(b, tolerance);
  Box extentA;
  for (const Box & box : boxesA)
  {
    extentA.extend(box);
  }
  Box extentB;
  for (const Box & box : boxesB)
  {
    extentB.extend(box);
  }
  // Only where both surfaces are can a pair intersect.
  const Box domain = extentA.intersection(extentB);
  if (domain.isEmpty())
  {
    return 0;
  }
  const auto useB = [&](std::size_t t)
  { return boxesB[t].intersects(domain) && !HasRepeatedCorner(b, static_cast<Eigen::Index>(t)); };
  std::size_t insertedB = 0;
  for (std::size_t t = 0; t < boxesB.size(); ++t)
  {
    insertedB += useB(t) ? 1 : 0;
  }
  BoxGrid grid(domain, 0.5 * (MeanExtent(boxesA, tolerance) + MeanExtent(boxesB, tolerance)), insertedB);
  grid.Insert(boxesB, useB);

  Eigen::Index count = 0;
  for (Eigen::Index ta = 0; ta < a.Triangles.rows(); ++ta)
  {
    const Box & boxA = boxesA[static_cast<std::size_t>(ta)];
    if (!boxA.intersects(domain) || HasRepeatedCorner(a, ta))
    {
      continue;
    }
    const Triangle3 cornersA = detail::TriangleCorners(a, ta);
    grid.ForEachCell(boxA.intersection(domain),
                     [&](std::size_t cell)
                     {
                       for (const int * tb = grid.CellBegin(cell); tb != grid.CellEnd(cell); ++tb)
                       {
                         const Box & boxB = boxesB[static_cast<std::size_t>(*tb)];
                         if (boxA.intersects(boxB) && grid.OwnsPair(cell, boxA, boxB) &&
                             detail::TrianglesIntersect(cornersA, detail::TriangleCorners(b, *tb), tolerance))
                         {
                           ++count;
                         }
                       }
                     });
  }
  return count;
}

} // namespace foldfree
