#include "ffTetrahedralMeshIO.h"

#include "ffFileExtension.h"
#include "ffInputError.h"

#include <tetgen.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

namespace foldfree
{
namespace
{

void
CheckReadable(const std::string & path)
{
  std::ifstream file(path);
  if (!std::filesystem::is_regular_file(path) || !file)
  {
    throw InputError(path + ": cannot read the file (missing or not readable)");
  }
}

TetrahedralMesh
ReadVTU(const std::string & path)
{
  CheckReadable(path);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->GlobalWarningDisplayOff();
  reader->Update();
  vtkUnstructuredGrid * grid = reader->GetOutput();
  if (reader->GetErrorCode() != 0 || !grid || grid->GetNumberOfPoints() == 0)
  {
    throw InputError(path + ": not a readable VTK XML UnstructuredGrid with points");
  }
  TetrahedralMesh mesh;
  mesh.Vertices.resize(grid->GetNumberOfPoints(), 3);
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    double x[3];
    grid->GetPoint(p, x);
    mesh.Vertices.row(p) << x[0], x[1], x[2];
  }
  const vtkIdType cells = grid->GetNumberOfCells();
  mesh.Tetrahedra.resize(cells, 4);
  for (vtkIdType c = 0; c < cells; ++c)
  {
    if (grid->GetCellType(c) != VTK_TETRA)
    {
      throw InputError(path + ": cell " + std::to_string(c) + " is of VTK type " +
                       std::to_string(grid->GetCellType(c)) + ", not a tetrahedron (VTK_TETRA = 10)");
    }
    vtkIdType count = 0;
    const vtkIdType * ids = nullptr;
    grid->GetCellPoints(c, count, ids);
    for (int k = 0; k < 4; ++k)
    {
      mesh.Tetrahedra(c, k) = static_cast<int>(ids[k]);
    }
  }
  for (const char * name : { "Region", "tetgen_region", "RegionId" })
  {
    vtkDataArray * regions = grid->GetCellData()->GetArray(name);
    if (regions && regions->GetNumberOfComponents() == 1 && regions->GetNumberOfTuples() == cells)
    {
      mesh.Regions.resize(cells);
      for (vtkIdType c = 0; c < cells; ++c)
      {
        mesh.Regions(c) = static_cast<int>(std::lround(regions->GetTuple1(c)));
      }
      break;
    }
  }
  return mesh;
}

// tetgenio's loaders print "Opening <file>." on standard output, which belongs to the caller (a command may write
// its results there); this keeps file descriptor 1 on /dev/null while they run.
class SilencedStandardOutput
{
public:
  SilencedStandardOutput()
  {
    std::fflush(stdout);
    m_Saved = dup(STDOUT_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    if (m_Saved >= 0 && null >= 0)
    {
      dup2(null, STDOUT_FILENO);
    }
    if (null >= 0)
    {
      close(null);
    }
  }
  ~SilencedStandardOutput()
  {
    std::fflush(stdout);
    if (m_Saved >= 0)
    {
      dup2(m_Saved, STDOUT_FILENO);
      close(m_Saved);
    }
  }
  SilencedStandardOutput(const SilencedStandardOutput &) = delete;
  SilencedStandardOutput &
  operator=(const SilencedStandardOutput &) = delete;

private:
  int m_Saved{ -1 };
};

TetrahedralMesh
ReadNodeEle(const std::string & path)
{
  std::filesystem::path base = path;
  base.replace_extension();
  const std::string nodePath = base.string() + ".node";
  const std::string elePath = base.string() + ".ele";
  CheckReadable(nodePath);
  CheckReadable(elePath);
  tetgenio io;
  const std::string baseName = base.string();
  std::vector<char> name(baseName.begin(), baseName.end());
  name.push_back('\0');
  bool nodesRead = false;
  bool tetrahedraRead = false;
  {
    const SilencedStandardOutput silenced;
    nodesRead = io.load_node(name.data()) && io.numberofpoints > 0;
    tetrahedraRead = nodesRead && io.load_tet(name.data()) && io.numberoftetrahedra > 0;
  }
  if (!nodesRead)
  {
    throw InputError(nodePath + ": not a readable TetGen .node file");
  }
  if (!tetrahedraRead)
  {
    throw InputError(elePath + ": not a readable TetGen .ele file (or no tetrahedra)");
  }
  if (io.numberofcorners != 4)
  {
    throw InputError(elePath + ": tetrahedra with " + std::to_string(io.numberofcorners) +
                     " nodes; only linear (4-node) tetrahedra are supported");
  }
  TetrahedralMesh mesh;
  mesh.Vertices.resize(io.numberofpoints, 3);
  std::copy(io.pointlist, io.pointlist + 3 * io.numberofpoints, mesh.Vertices.data());
  mesh.Tetrahedra.resize(io.numberoftetrahedra, 4);
  for (int t = 0; t < io.numberoftetrahedra; ++t)
  {
    for (int c = 0; c < 4; ++c)
    {
      mesh.Tetrahedra(t, c) = io.tetrahedronlist[t * 4 + c] - io.firstnumber;
    }
  }
  if (io.numberoftetrahedronattributes > 0)
  {
    mesh.Regions.resize(io.numberoftetrahedra);
    for (int t = 0; t < io.numberoftetrahedra; ++t)
    {
      mesh.Regions(t) =
        static_cast<int>(std::lround(io.tetrahedronattributelist[t * io.numberoftetrahedronattributes]));
    }
  }
  return mesh;
}

vtkSmartPointer<vtkDoubleArray>
ToVTKArray(const NamedArray & array)
{
  auto values = vtkSmartPointer<vtkDoubleArray>::New();
  values->SetName(array.Name.c_str());
  values->SetNumberOfComponents(static_cast<int>(array.Values.cols()));
  values->SetNumberOfTuples(array.Values.rows());
  for (Eigen::Index r = 0; r < array.Values.rows(); ++r)
  {
    for (Eigen::Index c = 0; c < array.Values.cols(); ++c)
    {
      values->SetComponent(r, static_cast<int>(c), array.Values(r, c));
    }
  }
  return values;
}

void
CheckArrays(const std::string & path, const std::vector<NamedArray> & arrays, Eigen::Index rows, const char * kind)
{
  for (const NamedArray & array : arrays)
  {
    if (array.Values.rows() != rows || array.Values.cols() < 1)
    {
      throw InputError(path + ": " + kind + " array '" + array.Name + "' has " + std::to_string(array.Values.rows()) +
                       " rows, expected " + std::to_string(rows));
    }
    if (!array.Values.allFinite())
    {
      throw InputError(path + ": " + kind + " array '" + array.Name + "' holds NaN or infinite values");
    }
  }
}
} // namespace

bool
IsTetrahedralMeshFile(const std::string & path)
{
  const std::string extension = LowerCaseExtension(path);
  return extension == ".vtu" || extension == ".node" || extension == ".ele";
}

TetrahedralMesh
ReadTetrahedralMesh(const std::string & path)
{
  const std::string extension = LowerCaseExtension(path);
  TetrahedralMesh mesh;
  if (extension == ".vtu")
  {
    mesh = ReadVTU(path);
  }
  else if (extension == ".node" || extension == ".ele")
  {
    mesh = ReadNodeEle(path);
  }
  else
  {
    throw InputError(path + ": unknown tetrahedral mesh format '" + extension + "' (supported: .vtu, .node/.ele)");
  }
  ValidateTetrahedralMesh(mesh, path);
  return mesh;
}

void
WriteTetrahedralMesh(const std::string & path,
                     const TetrahedralMesh & mesh,
                     const std::vector<NamedArray> & pointData,
                     const std::vector<NamedArray> & cellData)
{
  if (LowerCaseExtension(path) != ".vtu")
  {
    throw InputError(path + ": tetrahedral meshes are written as .vtu (VTK XML UnstructuredGrid)");
  }
  if (!mesh.Vertices.allFinite())
  {
    throw InputError(path + ": the mesh has NaN or infinite coordinates");
  }
  if ((mesh.Tetrahedra.array() < 0).any() || (mesh.Tetrahedra.array() >= mesh.Vertices.rows()).any())
  {
    throw InputError(path + ": a tetrahedron refers to a vertex that does not exist");
  }
  CheckArrays(path, pointData, mesh.Vertices.rows(), "point");
  CheckArrays(path, cellData, mesh.Tetrahedra.rows(), "cell");
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  if (!std::filesystem::is_directory(folder))
  {
    throw InputError(path + ": the folder " + folder.string() + " does not exist");
  }

  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.Vertices.rows());
  for (Eigen::Index v = 0; v < mesh.Vertices.rows(); ++v)
  {
    points->SetPoint(v, mesh.Vertices(v, 0), mesh.Vertices(v, 1), mesh.Vertices(v, 2));
  }
  grid->SetPoints(points);
  grid->Allocate(mesh.Tetrahedra.rows());
  for (Eigen::Index t = 0; t < mesh.Tetrahedra.rows(); ++t)
  {
    const vtkIdType ids[4] = {
      mesh.Tetrahedra(t, 0), mesh.Tetrahedra(t, 1), mesh.Tetrahedra(t, 2), mesh.Tetrahedra(t, 3)
    };
    grid->InsertNextCell(VTK_TETRA, 4, ids);
  }
  vtkNew<vtkIntArray> regions;
  regions->SetName("Region");
  regions->SetNumberOfTuples(mesh.Tetrahedra.rows());
  for (Eigen::Index t = 0; t < mesh.Tetrahedra.rows(); ++t)
  {
    regions->SetValue(t, RegionOf(mesh, t));
  }
  grid->GetCellData()->AddArray(regions);
  for (const NamedArray & array : cellData)
  {
    grid->GetCellData()->AddArray(ToVTKArray(array));
  }
  for (const NamedArray & array : pointData)
  {
    grid->GetPointData()->AddArray(ToVTKArray(array));
  }

  // Same extension, so that nothing but the rename distinguishes the temporary file.
  std::random_device random;
  const std::filesystem::path temporary =
    folder / ("." + target.stem().string() + ".tmp" + std::to_string(random()) + ".vtu");
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->GlobalWarningDisplayOff();
  writer->SetFileName(temporary.string().c_str());
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  const int written = writer->Write();
  std::error_code error;
  if (written != 1 || writer->GetErrorCode() != 0)
  {
    std::filesystem::remove(temporary, error);
    throw InputError(path + ": cannot write the file");
  }
  std::filesystem::rename(temporary, target, error);
  if (error)
  {
    std::filesystem::remove(temporary, error);
    throw InputError(path + ": cannot move the written file into place");
  }
}

} // namespace foldfree
