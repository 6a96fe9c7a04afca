#include "ffVDBFile.h"

#include "ffFileExtension.h"
#include "ffInputError.h"

#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>

namespace foldfree
{
namespace
{
void
CheckReadable(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path) || !file)
  {
    throw InputError(path + ": cannot read the file (missing or not readable)");
  }
}
} // namespace

std::string
VDBGridClassName(openvdb::GridClass gridClass)
{
  switch (gridClass)
  {
    case openvdb::GRID_LEVEL_SET:
      return "level set";
    case openvdb::GRID_FOG_VOLUME:
      return "fog volume";
    case openvdb::GRID_STAGGERED:
      return "staggered";
    default:
      return "unknown";
  }
}

void
InitializeOpenVDB()
{
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

std::vector<VDBGridInformation>
ListVDBGrids(const std::string & path)
{
  InitializeOpenVDB();
  CheckReadable(path);
  std::vector<VDBGridInformation> grids;
  try
  {
    openvdb::io::File file(path);
    file.open(false);
    const openvdb::GridPtrVecPtr headers = file.readAllGridMetadata();
    for (const openvdb::GridBase::Ptr & grid : *headers)
    {
      VDBGridInformation information;
      information.Name = grid->getName();
      information.Type = grid->type();
      information.Class = VDBGridClassName(grid->getGridClass());
      if (const auto count = grid->getMetadata<openvdb::Int64Metadata>(openvdb::GridBase::META_FILE_VOXEL_COUNT))
      {
        information.ActiveVoxels = count->value();
      }
      grids.push_back(information);
    }
    file.close();
  }
  catch (const openvdb::Exception & error)
  {
    throw InputError(path + ": not a readable OpenVDB file (" + error.what() + ")");
  }
  return grids;
}

openvdb::GridBase::Ptr
ReadVDBGrid(const std::string & path, const std::string & name)
{
  const std::vector<VDBGridInformation> grids = ListVDBGrids(path);
  if (grids.empty())
  {
    throw InputError(path + ": the file holds no grid");
  }
  std::string chosen = name.empty() ? grids.front().Name : name;
  bool found = false;
  std::string names;
  for (const VDBGridInformation & grid : grids)
  {
    found = found || grid.Name == chosen;
    names += (names.empty() ? "'" : ", '") + grid.Name + "'";
  }
  if (!found)
  {
    throw InputError(path + ": no grid named '" + chosen + "' (the file has " + names + ")");
  }
  try
  {
    openvdb::io::File file(path);
    file.open(false);
    openvdb::GridBase::Ptr grid = file.readGrid(chosen);
    file.close();
    return grid;
  }
  catch (const openvdb::Exception & error)
  {
    throw InputError(path + ": grid '" + chosen + "' cannot be read (" + error.what() + ")");
  }
}

void
WriteVDBGrids(const std::string & path, const openvdb::GridPtrVec & grids)
{
  InitializeOpenVDB();
  if (grids.empty())
  {
    throw InputError(path + ": no grid to write");
  }
  if (LowerCaseExtension(path) != ".vdb")
  {
    throw InputError(path + ": OpenVDB grids are written as .vdb");
  }
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  if (!std::filesystem::is_directory(folder))
  {
    throw InputError(path + ": the folder " + folder.string() + " does not exist");
  }
  std::random_device random;
  const std::filesystem::path temporary =
    folder / ("." + target.stem().string() + ".tmp" + std::to_string(random()) + ".vdb");
  std::error_code error;
  try
  {
    openvdb::io::File file(temporary.string());
    file.write(grids);
    file.close();
  }
  catch (const openvdb::Exception & exception)
  {
    std::filesystem::remove(temporary, error);
    throw InputError(path + ": cannot write the file (" + exception.what() + ")");
  }
  std::filesystem::rename(temporary, target, error);
  if (error)
  {
    std::filesystem::remove(temporary, error);
    throw InputError(path + ": cannot move the written file into place");
  }
}

openvdb::math::Transform::Ptr
LinearTransformFromGeometry(const openvdb::Vec3d & origin,
                            const openvdb::Vec3d & spacing,
                            const openvdb::Mat3d & direction)
{
  openvdb::Mat4d matrix = openvdb::Mat4d::identity();
  for (int row = 0; row < 3; ++row)
  {
    for (int column = 0; column < 3; ++column)
    {
      // Row `column` of M is index axis `column`'s world step: column `column` of direction diag(spacing).
      matrix(column, row) = direction(row, column) * spacing[column];
    }
    matrix(3, row) = origin[row];
  }
  return openvdb::math::Transform::createLinearTransform(matrix);
}

void
GeometryFromLinearTransform(const openvdb::math::Transform & transform,
                            openvdb::Vec3d & origin,
                            openvdb::Vec3d & spacing,
                            openvdb::Mat3d & direction,
                            const std::string & context)
{
  if (!transform.isLinear())
  {
    throw InputError(context + ": the grid's transform is not linear (frustum grids are not supported)");
  }
  origin = transform.indexToWorld(openvdb::Vec3d(0.0, 0.0, 0.0));
  for (int axis = 0; axis < 3; ++axis)
  {
    openvdb::Vec3d unit(0.0, 0.0, 0.0);
    unit[axis] = 1.0;
    const openvdb::Vec3d step = transform.indexToWorld(unit) - origin;
    spacing[axis] = step.length();
    if (!(spacing[axis] > 0.0))
    {
      throw InputError(context + ": the grid's transform is singular");
    }
    for (int row = 0; row < 3; ++row)
    {
      direction(row, axis) = step[row] / spacing[axis];
    }
  }
  if (!(std::abs(direction.det()) > 1e-9))
  {
    throw InputError(context + ": the grid's transform is singular");
  }
}

} // namespace foldfree
