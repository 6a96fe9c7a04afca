#include "ffVDBFile.h"

#include "ffFileExtension.h"
#include "ffInputError.h"
#include "ffInputFileCheck.h"

#include <filesystem>
#include <fstream>
#include <cstring>
#include <iterator>
#include <mutex>
#include <random>

namespace foldfree
{
namespace
{
void
CheckReadable(const std::string & path)
{
  const std::string problem = InputFileProblem(path);
  if (!problem.empty())
  {
    throw InputError(path + ": " + problem);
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

/** What is wrong with the structure of the OpenVDB file `path`, or "": OpenVDB's reader allocates every string length
 * and count its file declares (a file cut after 64 bytes made it ask for gigabytes, and sometimes hang), so the header,
 * the file's metadata and the grid descriptors are walked here first, as io::Archive::readHeader, MetaMap::readMeta
 * and GridDescriptor::read read them, with every length bounded by the bytes left and every grid's end inside the
 * file. */
std::string
VDBStructureProblem(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::size_t at = 0;
  std::string problem;
  const auto take = [&](std::size_t count, const char * what) -> const char *
  {
    if (!problem.empty() || count > bytes.size() - at)
    {
      if (problem.empty())
      {
        problem =
          std::string("the file ends inside its ") + what + " (truncated at byte " + std::to_string(bytes.size()) + ")";
      }
      return nullptr;
    }
    const char * data = bytes.data() + at;
    at += count;
    return data;
  };
  const auto integer = [&](auto value, const char * what)
  {
    if (const char * data = take(sizeof(value), what))
    {
      std::memcpy(&value, data, sizeof(value));
    }
    return value;
  };
  const auto text = [&](const char * what)
  {
    const std::uint32_t length = integer(std::uint32_t{ 0 }, what);
    take(length, what);
  };
  if (integer(std::int64_t{ 0 }, "header") != 0x56444220) // "VDB "
  {
    return problem.empty() ? "not an OpenVDB file (no VDB magic number)" : problem;
  }
  std::uint32_t version = integer(std::uint32_t{ 0 }, "header");
  if (version < 211)
  {
    const std::uint32_t minor = integer(std::uint32_t{ 0 }, "header");
    version = 100 * version + 10 * minor + integer(std::uint32_t{ 0 }, "header");
  }
  else
  {
    take(8, "header"); // library major and minor version
  }
  const char * offsetsFlag = version >= 212 ? take(1, "header") : nullptr;
  const bool gridOffsets = version < 212 || (offsetsFlag && *offsetsFlag != 0);
  if (version >= 220 && version < 222)
  {
    take(1, "header"); // compression flag
  }
  take(version >= 218 ? 36 : 16, "header"); // the UUID: text from file version 218 (boost::uuid) on
  const std::uint32_t metadata = integer(std::uint32_t{ 0 }, "metadata");
  for (std::uint32_t m = 0; m < metadata && problem.empty(); ++m)
  {
    text("metadata");
    text("metadata");
    text("metadata");
  }
  if (!gridOffsets || !problem.empty())
  {
    return problem;
  }
  const std::uint32_t grids = integer(std::uint32_t{ 0 }, "grid count");
  for (std::uint32_t g = 0; g < grids && problem.empty(); ++g)
  {
    text("grid descriptor");
    text("grid descriptor");
    if (version >= 216)
    {
      text("grid descriptor"); // the instance parent
    }
    const std::int64_t gridStart = integer(std::int64_t{ 0 }, "grid descriptor");
    const std::int64_t blockStart = integer(std::int64_t{ 0 }, "grid descriptor");
    const std::int64_t end = integer(std::int64_t{ 0 }, "grid descriptor");
    if (!problem.empty())
    {
      break;
    }
    const std::int64_t size = std::int64_t(bytes.size());
    if (!(std::int64_t(at) <= gridStart && gridStart <= blockStart && blockStart <= end && end <= size))
    {
      return "grid " + std::to_string(g + 1) + " of " + std::to_string(grids) + " declares its data at bytes " +
             std::to_string(gridStart) + " to " + std::to_string(end) + ", outside the file's " + std::to_string(size) +
             " bytes (truncated?)";
    }
    at = std::size_t(end);
  }
  return problem;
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
  const std::string damaged = VDBStructureProblem(path);
  if (!damaged.empty())
  {
    throw InputError(path + ": not a readable OpenVDB file: " + damaged);
  }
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
