#ifndef itkTetrahedralMeshConversion_h
#define itkTetrahedralMeshConversion_h

#include "ffTetrahedralMesh.h"

#include "itkCellInterface.h"
#include "itkMesh.h"
#include "itkTetrahedronCell.h"

#include <type_traits>
#include <unordered_map>

namespace itk
{

/** Converts a foldfree::TetrahedralMesh (what Tetrahedralize() returns from TetGen, or what ReadTetrahedralMesh()
 * reads) to an itk::Mesh of TetrahedronCell: point identifiers 0..#V-1, cell identifiers 0..#T-1 and, when the
 * mesh's cell pixel type is arithmetic, the region of each tetrahedron as its cell data.
 * \ingroup FoldFreeTetMesh
 */
template <typename TMesh>
typename TMesh::Pointer
TetrahedralMeshToITKMesh(const foldfree::TetrahedralMesh & tetrahedra)
{
  static_assert(TMesh::PointDimension == 3, "tetrahedral meshes live in 3-D");
  using CellType = typename TMesh::CellType;
  using TetrahedronType = TetrahedronCell<CellType>;
  auto mesh = TMesh::New();
  for (Eigen::Index v = 0; v < tetrahedra.Vertices.rows(); ++v)
  {
    typename TMesh::PointType point;
    for (unsigned int d = 0; d < 3; ++d)
    {
      point[d] = static_cast<typename TMesh::CoordRepType>(tetrahedra.Vertices(v, d));
    }
    mesh->SetPoint(static_cast<typename TMesh::PointIdentifier>(v), point);
  }
  for (Eigen::Index t = 0; t < tetrahedra.Tetrahedra.rows(); ++t)
  {
    typename CellType::CellAutoPointer cell;
    cell.TakeOwnership(new TetrahedronType);
    for (unsigned int c = 0; c < 4; ++c)
    {
      cell->SetPointId(c, static_cast<typename TMesh::PointIdentifier>(tetrahedra.Tetrahedra(t, c)));
    }
    const auto identifier = static_cast<typename TMesh::CellIdentifier>(t);
    mesh->SetCell(identifier, cell);
    if constexpr (std::is_arithmetic_v<typename TMesh::CellPixelType>)
    {
      mesh->SetCellData(identifier, static_cast<typename TMesh::CellPixelType>(foldfree::RegionOf(tetrahedra, t)));
    }
  }
  return mesh;
}

/** The tetrahedra of an itk::Mesh as a foldfree::TetrahedralMesh. Vertices are the mesh's points in the order of
 * its points container; `pointIdentifiers`, when given, receives the identifier of each row (itk::Mesh identifiers
 * need not be contiguous). Cells of lower dimension (vertices, lines, triangles: boundary cells) are skipped;
 * a 3-D cell other than a tetrahedron throws, naming the cell. When the cell pixel type is arithmetic and every
 * tetrahedron has cell data, it becomes Regions.
 * \ingroup FoldFreeTetMesh
 */
template <typename TMesh>
foldfree::TetrahedralMesh
ITKMeshToTetrahedralMesh(const TMesh * mesh, std::vector<typename TMesh::PointIdentifier> * pointIdentifiers = nullptr)
{
  static_assert(TMesh::PointDimension == 3, "tetrahedral meshes live in 3-D");
  foldfree::TetrahedralMesh result;
  std::unordered_map<typename TMesh::PointIdentifier, int> row;
  result.Vertices.resize(static_cast<Eigen::Index>(mesh->GetNumberOfPoints()), 3);
  if (pointIdentifiers)
  {
    pointIdentifiers->clear();
  }
  int next = 0;
  for (auto point = mesh->GetPoints()->Begin(); point != mesh->GetPoints()->End(); ++point, ++next)
  {
    row[point.Index()] = next;
    for (unsigned int d = 0; d < 3; ++d)
    {
      result.Vertices(next, d) = static_cast<double>(point.Value()[d]);
    }
    if (pointIdentifiers)
    {
      pointIdentifiers->push_back(point.Index());
    }
  }
  std::vector<std::array<int, 4>> tetrahedra;
  std::vector<int> regions;
  bool allRegions = std::is_arithmetic_v<typename TMesh::CellPixelType>;
  if (mesh->GetCells())
  {
    for (auto cell = mesh->GetCells()->Begin(); cell != mesh->GetCells()->End(); ++cell)
    {
      const auto * value = cell.Value();
      if (value->GetType() != CellGeometryEnum::TETRAHEDRON_CELL)
      {
        if (value->GetDimension() >= 3)
        {
          itkGenericExceptionMacro(<< "itk::Mesh cell " << cell.Index() << " is a 3-D cell of type "
                                   << static_cast<int>(value->GetType()) << ", not a tetrahedron");
        }
        continue;
      }
      std::array<int, 4> corners{};
      unsigned int c = 0;
      for (auto id = value->PointIdsBegin(); id != value->PointIdsEnd(); ++id, ++c)
      {
        const auto found = row.find(*id);
        if (found == row.end())
        {
          itkGenericExceptionMacro(<< "itk::Mesh cell " << cell.Index() << " refers to point " << *id
                                   << ", which the mesh does not have");
        }
        corners[c] = found->second;
      }
      tetrahedra.push_back(corners);
      if constexpr (std::is_arithmetic_v<typename TMesh::CellPixelType>)
      {
        typename TMesh::CellPixelType data{};
        if (allRegions && mesh->GetCellData(cell.Index(), &data))
        {
          regions.push_back(static_cast<int>(data));
        }
        else
        {
          allRegions = false;
        }
      }
    }
  }
  result.Tetrahedra.resize(static_cast<Eigen::Index>(tetrahedra.size()), 4);
  for (std::size_t t = 0; t < tetrahedra.size(); ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      result.Tetrahedra(static_cast<Eigen::Index>(t), c) = tetrahedra[t][c];
    }
  }
  if (allRegions && regions.size() == tetrahedra.size() && !regions.empty())
  {
    result.Regions = Eigen::Map<const Eigen::VectorXi>(regions.data(), static_cast<Eigen::Index>(regions.size()));
  }
  return result;
}

} // namespace itk

#endif
