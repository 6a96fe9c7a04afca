#pragma once

#include "ffTriangleSurface.h"

#include <Eigen/Core>

namespace foldfree
{

/** \class TetrahedralMesh
 * \brief A tetrahedral mesh in physical space. Every tetrahedron (a, b, c, d) is positively oriented:
 * (b - a) . ((c - a) x (d - a)) > 0, the convention of TetGen and VTK.
 * \ingroup FoldFreeTetMesh
 */
struct TetrahedralMesh
{
  /** #V by 3 */
  PointMatrix<3> Vertices;
  /** #T by 4 indices into Vertices */
  CellMatrix<4> Tetrahedra;
  /** #T region (material) index per tetrahedron, >= 1; empty means one region. */
  Eigen::VectorXi Regions;
};

/** Signed volumes of the tetrahedra of `tetrahedra` with corners at rows of `vertices`: one sixth of
 * (b - a) . ((c - a) x (d - a)). */
Eigen::VectorXd
SignedVolumes(const Eigen::Ref<const PointMatrix<3>> & vertices, const CellMatrix<4> & tetrahedra);

/** The region of tetrahedron `t` (1 when the mesh has no region array). */
inline int
RegionOf(const TetrahedralMesh & mesh, Eigen::Index t)
{
  return mesh.Regions.size() == 0 ? 1 : mesh.Regions(t);
}

/** The faces where the region changes: the mesh boundary (region outside = 0) and the interfaces between regions,
 * each triangle oriented with its normal pointing out of the region on its inside. Vertices are the mesh's
 * vertices (same indices, so the surface follows any deformation of the mesh); cell arrays `RegionInside` and
 * `RegionOutside` say which regions a triangle separates. */
TriangleSurface
RegionBoundarySurface(const TetrahedralMesh & mesh);

/** The same surface with only the vertices it uses (renumbered), for writing. */
TriangleSurface
CompactSurface(const TriangleSurface & surface);

/** Mean length of the distinct edges of the tetrahedra (the mesh's length scale). */
double
MeanEdgeLength(const TetrahedralMesh & mesh);

/** Checks a mesh read from a file or given by a caller. Throws InputError naming `source` and the tetrahedron or
 * vertex at fault: no tetrahedra, an index out of range, a repeated corner, NaN/Inf coordinates, a region array of
 * the wrong length, a tetrahedron with zero volume, a mesh whose tetrahedra have both orientations (it is folded
 * already). A mesh whose tetrahedra are all negatively oriented is reordered (last two corners swapped), since
 * writers differ on the convention; `reoriented` is then the number of tetrahedra, else 0. */
void
ValidateTetrahedralMesh(TetrahedralMesh & mesh, const std::string & source, Eigen::Index * reoriented = nullptr);

} // namespace foldfree
