#pragma once

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

namespace foldfree
{

/** What a grid of a .vdb file is, read from its header only. */
struct VDBGridInformation
{
  std::string Name;
  /** OpenVDB's type name, e.g. "Tree_float_5_4_3". */
  std::string Type;
  /** "level set", "fog volume", "staggered" or "unknown" (OpenVDB's grid class). */
  std::string Class;
  /** Active voxel count from the file's metadata, -1 when the file does not say. */
  long long ActiveVoxels{ -1 };
};

/** "level set", "fog volume", "staggered" or "unknown". */
std::string
VDBGridClassName(openvdb::GridClass gridClass);

/** Calls openvdb::initialize() once (grid types must be registered before any file is read). */
void
InitializeOpenVDB();

/** The grids of `path`, in file order. Throws InputError beginning with `path`: missing or unreadable file, not a
 * VDB file. */
std::vector<VDBGridInformation>
ListVDBGrids(const std::string & path);

/** Reads grid `name` of `path` (the first grid when `name` is empty). Throws InputError beginning with `path`:
 * missing file, not a VDB file, no grid of that name (the message lists the grids there are), an empty file. */
openvdb::GridBase::Ptr
ReadVDBGrid(const std::string & path, const std::string & name = "");

/** Writes `grids` to `path` (a .vdb), through a temporary file renamed into place. Throws InputError beginning with
 * `path`: no grids, an extension other than .vdb, an unwritable folder. */
void
WriteVDBGrids(const std::string & path, const openvdb::GridPtrVec & grids);

/** OpenVDB's linear index-to-world transform of ITK's geometry physical = origin + direction diag(spacing) index
 * (OpenVDB multiplies row vectors: world = [i j k 1] M, so M holds (direction diag(spacing)) transposed and the
 * origin as its last row). Voxel centres sit at integer indices in both. */
openvdb::math::Transform::Ptr
LinearTransformFromGeometry(const openvdb::Vec3d & origin,
                            const openvdb::Vec3d & spacing,
                            const openvdb::Mat3d & direction);

/** The inverse of LinearTransformFromGeometry: origin, spacing (column norms) and direction of an affine transform.
 * Throws InputError naming `context` when the transform is not affine or is singular. */
void
GeometryFromLinearTransform(const openvdb::math::Transform & transform,
                            openvdb::Vec3d & origin,
                            openvdb::Vec3d & spacing,
                            openvdb::Mat3d & direction,
                            const std::string & context);

} // namespace foldfree
