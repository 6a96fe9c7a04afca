#include "ffTetrahedralMesh.h"

#include "ffInputError.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

namespace foldfree
{
namespace
{
// Faces of a positively oriented tetrahedron (a, b, c, d), each counter-clockwise seen from outside: face f is
// opposite corner f.
constexpr int OutwardFaces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };

struct FaceRecord
{
  std::array<int, 3> Key; // sorted corners
  int Tetrahedron;
  int Face;
};

std::vector<FaceRecord>
SortedFaces(const CellMatrix<4> & tetrahedra)
{
  std::vector<FaceRecord> faces;
  faces.reserve(static_cast<std::size_t>(tetrahedra.rows()) * 4);
  for (Eigen::Index t = 0; t < tetrahedra.rows(); ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      std::array<int, 3> key{
        { tetrahedra(t, OutwardFaces[f][0]), tetrahedra(t, OutwardFaces[f][1]), tetrahedra(t, OutwardFaces[f][2]) }
      };
      std::sort(key.begin(), key.end());
      faces.push_back(FaceRecord{ key, static_cast<int>(t), f });
    }
  }
  std::sort(faces.begin(), faces.end(), [](const FaceRecord & a, const FaceRecord & b) { return a.Key < b.Key; });
  return faces;
}
} // namespace

Eigen::VectorXd
SignedVolumes(const Eigen::Ref<const PointMatrix<3>> & vertices, const CellMatrix<4> & tetrahedra)
{
  Eigen::VectorXd volumes(tetrahedra.rows());
  for (Eigen::Index t = 0; t < tetrahedra.rows(); ++t)
  {
    const Eigen::Vector3d a = vertices.row(tetrahedra(t, 0)).transpose();
    const Eigen::Vector3d b = vertices.row(tetrahedra(t, 1)).transpose();
    const Eigen::Vector3d c = vertices.row(tetrahedra(t, 2)).transpose();
    const Eigen::Vector3d d = vertices.row(tetrahedra(t, 3)).transpose();
    volumes(t) = (b - a).dot((c - a).cross(d - a)) / 6.0;
  }
  return volumes;
}

TriangleSurface
RegionBoundarySurface(const TetrahedralMesh & mesh)
{
  const std::vector<FaceRecord> faces = SortedFaces(mesh.Tetrahedra);
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> inside;
  std::vector<int> outside;
  auto addFace = [&](const FaceRecord & record, int regionOutside)
  {
    const auto & corners = OutwardFaces[record.Face];
    triangles.push_back({ { mesh.Tetrahedra(record.Tetrahedron, corners[0]),
                            mesh.Tetrahedra(record.Tetrahedron, corners[1]),
                            mesh.Tetrahedra(record.Tetrahedron, corners[2]) } });
    inside.push_back(RegionOf(mesh, record.Tetrahedron));
    outside.push_back(regionOutside);
  };
  for (std::size_t first = 0; first < faces.size();)
  {
    std::size_t last = first + 1;
    while (last < faces.size() && faces[last].Key == faces[first].Key)
    {
      ++last;
    }
    if (last - first == 1)
    {
      addFace(faces[first], 0);
    }
    else if (last - first == 2)
    {
      const int regionA = RegionOf(mesh, faces[first].Tetrahedron);
      const int regionB = RegionOf(mesh, faces[first + 1].Tetrahedron);
      // An interface faces out of the deeper (higher-numbered) region: the outward normal of the inner object.
      if (regionA > regionB)
      {
        addFace(faces[first], regionB);
      }
      else if (regionB > regionA)
      {
        addFace(faces[first + 1], regionA);
      }
    }
    first = last;
  }
  TriangleSurface surface;
  surface.Vertices = mesh.Vertices;
  surface.Triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  Eigen::MatrixXd insideArray(static_cast<Eigen::Index>(triangles.size()), 1);
  Eigen::MatrixXd outsideArray(static_cast<Eigen::Index>(triangles.size()), 1);
  for (std::size_t k = 0; k < triangles.size(); ++k)
  {
    const auto row = static_cast<Eigen::Index>(k);
    surface.Triangles.row(row) << triangles[k][0], triangles[k][1], triangles[k][2];
    insideArray(row) = inside[k];
    outsideArray(row) = outside[k];
  }
  surface.CellData.push_back(NamedArray{ "RegionInside", insideArray });
  surface.CellData.push_back(NamedArray{ "RegionOutside", outsideArray });
  return surface;
}

TriangleSurface
CompactSurface(const TriangleSurface & surface)
{
  std::vector<int> newIndex(static_cast<std::size_t>(surface.Vertices.rows()), -1);
  std::vector<int> kept;
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      int & index = newIndex[static_cast<std::size_t>(surface.Triangles(t, c))];
      if (index < 0)
      {
        index = static_cast<int>(kept.size());
        kept.push_back(surface.Triangles(t, c));
      }
    }
  }
  TriangleSurface compact;
  compact.Vertices.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k)
  {
    compact.Vertices.row(static_cast<Eigen::Index>(k)) = surface.Vertices.row(kept[k]);
  }
  compact.Triangles.resize(surface.Triangles.rows(), 3);
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      compact.Triangles(t, c) = newIndex[static_cast<std::size_t>(surface.Triangles(t, c))];
    }
  }
  for (const NamedArray & array : surface.PointData)
  {
    NamedArray compacted{ array.Name, Eigen::MatrixXd(static_cast<Eigen::Index>(kept.size()), array.Values.cols()) };
    for (std::size_t k = 0; k < kept.size(); ++k)
    {
      compacted.Values.row(static_cast<Eigen::Index>(k)) = array.Values.row(kept[k]);
    }
    compact.PointData.push_back(std::move(compacted));
  }
  compact.CellData = surface.CellData;
  return compact;
}

double
MeanEdgeLength(const TetrahedralMesh & mesh)
{
  static constexpr int Edges[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<std::size_t>(mesh.Tetrahedra.rows()) * 6);
  for (Eigen::Index t = 0; t < mesh.Tetrahedra.rows(); ++t)
  {
    for (const auto & edge : Edges)
    {
      const int a = mesh.Tetrahedra(t, edge[0]);
      const int b = mesh.Tetrahedra(t, edge[1]);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (edges.empty())
  {
    return 0.0;
  }
  double sum = 0.0;
  for (const auto & [a, b] : edges)
  {
    sum += (mesh.Vertices.row(a) - mesh.Vertices.row(b)).norm();
  }
  return sum / static_cast<double>(edges.size());
}

void
ValidateTetrahedralMesh(TetrahedralMesh & mesh, const std::string & source, Eigen::Index * reoriented)
{
  if (reoriented)
  {
    *reoriented = 0;
  }
  auto fail = [&](const std::string & message) { throw InputError(source + ": " + message); };
  if (mesh.Tetrahedra.rows() == 0)
  {
    fail("no tetrahedra");
  }
  if (!mesh.Vertices.allFinite())
  {
    for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
    {
      if (!mesh.Vertices.row(v).allFinite())
      {
        fail("vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
      }
    }
  }
  if (mesh.Regions.size() != 0 && mesh.Regions.size() != mesh.Tetrahedra.rows())
  {
    fail("the region array has " + std::to_string(mesh.Regions.size()) + " values for " +
         std::to_string(mesh.Tetrahedra.rows()) + " tetrahedra");
  }
  for (Eigen::Index t = 0; t < mesh.Tetrahedra.rows(); ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      const int index = mesh.Tetrahedra(t, c);
      if (index < 0 || index >= mesh.Vertices.rows())
      {
        fail("tetrahedron " + std::to_string(t) + " refers to vertex " + std::to_string(index) + ", but there are " +
             std::to_string(mesh.Vertices.rows()) + " vertices");
      }
      for (int other = 0; other < c; ++other)
      {
        if (mesh.Tetrahedra(t, other) == index)
        {
          fail("tetrahedron " + std::to_string(t) + " repeats vertex " + std::to_string(index));
        }
      }
    }
  }
  const Eigen::VectorXd volumes = SignedVolumes(mesh.Vertices, mesh.Tetrahedra);
  const double scale = volumes.cwiseAbs().maxCoeff();
  Eigen::Index positive = 0;
  Eigen::Index negative = 0;
  Eigen::Index firstNegative = -1;
  Eigen::Index firstPositive = -1;
  for (Eigen::Index t = 0; t < volumes.size(); ++t)
  {
    // Relative to the largest tetrahedron: TetGen's sliver removal leaves volumes far above this.
    if (!(std::abs(volumes(t)) > 1e-14 * scale))
    {
      std::ostringstream message;
      message << "tetrahedron " << t << " has zero volume (" << volumes(t) << ")";
      fail(message.str());
    }
    if (volumes(t) > 0)
    {
      ++positive;
      firstPositive = firstPositive < 0 ? t : firstPositive;
    }
    else
    {
      ++negative;
      firstNegative = firstNegative < 0 ? t : firstNegative;
    }
  }
  if (positive > 0 && negative > 0)
  {
    fail("the tetrahedra have both orientations (" + std::to_string(positive) + " positive, " +
         std::to_string(negative) + " negative, e.g. tetrahedron " +
         std::to_string(positive >= negative ? firstNegative : firstPositive) +
         "): the mesh is folded or inconsistently ordered");
  }
  if (negative > 0)
  {
    mesh.Tetrahedra.col(2).swap(mesh.Tetrahedra.col(3));
    if (reoriented)
    {
      *reoriented = negative;
    }
  }
  const std::vector<FaceRecord> faces = SortedFaces(mesh.Tetrahedra);
  for (std::size_t k = 2; k < faces.size(); ++k)
  {
    if (faces[k].Key == faces[k - 2].Key)
    {
      fail("the face (" + std::to_string(faces[k].Key[0]) + ", " + std::to_string(faces[k].Key[1]) + ", " +
           std::to_string(faces[k].Key[2]) + ") belongs to more than two tetrahedra (e.g. " +
           std::to_string(faces[k].Tetrahedron) + "): the mesh is not a manifold");
    }
  }
}

} // namespace foldfree
