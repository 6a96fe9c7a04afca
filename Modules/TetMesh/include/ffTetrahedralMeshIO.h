#pragma once

#include "ffTetrahedralMesh.h"

#include <string>
#include <vector>

namespace foldfree
{

/** True if `path` names a tetrahedral mesh file ReadTetrahedralMesh reads (by extension). */
bool
IsTetrahedralMeshFile(const std::string & path);

/** Reads a tetrahedral mesh: `.vtu` (VTK XML UnstructuredGrid; every cell must be a VTK_TETRA; an integer cell
 * array `Region` or `tetgen_region` becomes Regions) or TetGen `.node` with the `.ele` of the same name (read by
 * FoldFree's own parser, which checks every count, index and number before anything is allocated; the first
 * tetrahedron attribute becomes Regions). The mesh is validated (ValidateTetrahedralMesh).
 * Throws InputError with a message beginning with the file at fault (and for .node/.ele the 1-based line and field):
 * missing or unreadable file, no points, a declared count larger than the file, a node index out of range, a
 * coordinate that is not a finite number, a cell that is not a tetrahedron (naming its index and type), second-order
 * .ele, invalid mesh. */
TetrahedralMesh
ReadTetrahedralMesh(const std::string & path);

/** Writes `mesh` as a `.vtu` (binary, appended; cell array `Region`, then `cellData`; point arrays `pointData`)
 * through a temporary file renamed into place: on InputError (message beginning with `path`) no file is left
 * behind. Throws for an extension other than .vtu, array row counts that do not match, NaN/Inf, an unwritable
 * folder. */
void
WriteTetrahedralMesh(const std::string & path,
                     const TetrahedralMesh & mesh,
                     const std::vector<NamedArray> & pointData = {},
                     const std::vector<NamedArray> & cellData = {});

} // namespace foldfree
