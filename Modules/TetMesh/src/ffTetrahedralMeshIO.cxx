#include "ffTetrahedralMeshIO.h"

#include "ffCSVFields.h"
#include "ffFileExtension.h"
#include "ffInputError.h"
#include "ffInputFileCheck.h"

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

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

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

// The lines of a TetGen .node or .ele file that hold data: '#' starts a comment, blank lines are skipped, and each
// keeps its 1-based line number for the messages. TetGen's own loaders are not used: they trust the declared counts
// and indices (a count of 2e9 or a truncated file aborts the process inside them).
struct TetGenLine
{
  std::size_t Number{ 0 };
  std::vector<std::string> Fields;
};

std::vector<TetGenLine>
ReadTetGenLines(const std::string & path)
{
  // Read whole, with a byte order mark dropped and CR LF or lone CR line ends made LF (files from other systems).
  std::string contents;
  const std::string problem = ReadTableFile(path, contents);
  if (!problem.empty())
  {
    throw InputError(path + ": " + problem);
  }
  std::istringstream file(contents);
  std::vector<TetGenLine> lines;
  std::string text;
  std::size_t number = 0;
  while (std::getline(file, text))
  {
    ++number;
    const std::size_t comment = text.find('#');
    if (comment != std::string::npos)
    {
      text.erase(comment);
    }
    TetGenLine line;
    line.Number = number;
    std::size_t position = 0;
    while (position < text.size())
    {
      while (position < text.size() &&
             (std::isspace(static_cast<unsigned char>(text[position])) || text[position] == ','))
      {
        ++position;
      }
      const std::size_t first = position;
      while (position < text.size() && !std::isspace(static_cast<unsigned char>(text[position])) &&
             text[position] != ',')
      {
        ++position;
      }
      if (position > first)
      {
        line.Fields.push_back(text.substr(first, position - first));
      }
    }
    if (!line.Fields.empty())
    {
      lines.push_back(std::move(line));
    }
  }
  if (file.bad())
  {
    throw InputError(path + ": reading failed after line " + std::to_string(number));
  }
  return lines;
}

std::string
Where(const std::string & path, const TetGenLine & line, std::size_t field)
{
  return path + " line " + std::to_string(line.Number) + " field " + std::to_string(field + 1);
}

long long
ParseTetGenInteger(const std::string & path, const TetGenLine & line, std::size_t field, const char * what)
{
  if (field >= line.Fields.size())
  {
    throw InputError(path + " line " + std::to_string(line.Number) + ": " + what + " is missing");
  }
  const std::string & text = line.Fields[field];
  errno = 0;
  char * end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE)
  {
    throw InputError(Where(path, line, field) + ": " + what + " '" + text.substr(0, 40) + "' is not an integer");
  }
  return value;
}

double
ParseTetGenReal(const std::string & path, const TetGenLine & line, std::size_t field, const char * what)
{
  if (field >= line.Fields.size())
  {
    throw InputError(path + " line " + std::to_string(line.Number) + ": " + what + " is missing");
  }
  const std::string & text = line.Fields[field];
  char * end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(value))
  {
    throw InputError(Where(path, line, field) + ": " + what + " '" + text.substr(0, 40) + "' is not a finite number");
  }
  return value;
}

// A count in a header: non-negative, and no more than the data lines that follow (a truncated file is refused before
// anything is allocated).
std::size_t
ParseTetGenCount(const std::string & path, const std::vector<TetGenLine> & lines, const char * what)
{
  const long long count = ParseTetGenInteger(path, lines.front(), 0, what);
  const std::size_t available = lines.size() - 1;
  if (count < 1)
  {
    throw InputError(Where(path, lines.front(), 0) + ": " + what + " " + std::to_string(count) +
                     ": must be at least 1");
  }
  if (static_cast<unsigned long long>(count) > available)
  {
    throw InputError(Where(path, lines.front(), 0) + ": " + what + " " + std::to_string(count) + ", but the file has " +
                     std::to_string(available) + " data lines (truncated?)");
  }
  return static_cast<std::size_t>(count);
}

TetrahedralMesh
ReadNodeEle(const std::string & path)
{
  std::filesystem::path base = path;
  base.replace_extension();
  const std::string nodePath = base.string() + ".node";
  const std::string elePath = base.string() + ".ele";
  const std::vector<TetGenLine> nodes = ReadTetGenLines(nodePath);
  const std::vector<TetGenLine> elements = ReadTetGenLines(elePath);
  if (nodes.empty())
  {
    throw InputError(nodePath + ": no header line (<points> <dimension> <attributes> <boundary markers>)");
  }
  if (elements.empty())
  {
    throw InputError(elePath + ": no header line (<tetrahedra> <nodes per tetrahedron> <attributes>)");
  }

  // .node: <points> <dimension = 3> [<attributes> [<boundary markers 0|1>]], then <index> <x> <y> <z> ...
  const std::size_t pointCount = ParseTetGenCount(nodePath, nodes, "number of points");
  const long long dimension =
    nodes.front().Fields.size() > 1 ? ParseTetGenInteger(nodePath, nodes.front(), 1, "dimension") : 3;
  if (dimension != 3)
  {
    throw InputError(Where(nodePath, nodes.front(), 1) + ": dimension " + std::to_string(dimension) +
                     ": tetrahedral meshes are 3-D");
  }
  TetrahedralMesh mesh;
  mesh.Vertices.resize(Eigen::Index(pointCount), 3);
  long long firstIndex = 0;
  for (std::size_t p = 0; p < pointCount; ++p)
  {
    const TetGenLine & line = nodes[p + 1];
    const long long index = ParseTetGenInteger(nodePath, line, 0, "point index");
    if (p == 0)
    {
      if (index != 0 && index != 1)
      {
        throw InputError(Where(nodePath, line, 0) + ": the first point's index is " + std::to_string(index) +
                         "; TetGen numbers points from 0 or 1");
      }
      firstIndex = index;
    }
    else if (index != firstIndex + static_cast<long long>(p))
    {
      throw InputError(Where(nodePath, line, 0) + ": point index " + std::to_string(index) + ", expected " +
                       std::to_string(firstIndex + static_cast<long long>(p)) + " (points are numbered in order)");
    }
    for (int d = 0; d < 3; ++d)
    {
      mesh.Vertices(Eigen::Index(p), d) = ParseTetGenReal(nodePath, line, std::size_t(d) + 1, "coordinate");
    }
  }

  // .ele: <tetrahedra> <nodes per tetrahedron = 4> [<attributes>], then <index> <n1> <n2> <n3> <n4> [<region>].
  const std::size_t tetrahedronCount = ParseTetGenCount(elePath, elements, "number of tetrahedra");
  const long long corners =
    elements.front().Fields.size() > 1 ? ParseTetGenInteger(elePath, elements.front(), 1, "nodes per tetrahedron") : 4;
  if (corners != 4)
  {
    throw InputError(Where(elePath, elements.front(), 1) + ": tetrahedra with " + std::to_string(corners) +
                     " nodes; only linear (4-node) tetrahedra are supported");
  }
  const long long attributes =
    elements.front().Fields.size() > 2 ? ParseTetGenInteger(elePath, elements.front(), 2, "number of attributes") : 0;
  if (attributes < 0 || attributes > 1000)
  {
    throw InputError(Where(elePath, elements.front(), 2) + ": number of attributes " + std::to_string(attributes) +
                     ": must lie in [0, 1000]");
  }
  mesh.Tetrahedra.resize(Eigen::Index(tetrahedronCount), 4);
  if (attributes > 0)
  {
    mesh.Regions.resize(Eigen::Index(tetrahedronCount));
  }
  const long long lastIndex = firstIndex + static_cast<long long>(pointCount) - 1;
  for (std::size_t t = 0; t < tetrahedronCount; ++t)
  {
    const TetGenLine & line = elements[t + 1];
    ParseTetGenInteger(elePath, line, 0, "tetrahedron index");
    for (int c = 0; c < 4; ++c)
    {
      const long long node = ParseTetGenInteger(elePath, line, std::size_t(c) + 1, "node index");
      if (node < firstIndex || node > lastIndex)
      {
        throw InputError(Where(elePath, line, std::size_t(c) + 1) + ": node index " + std::to_string(node) +
                         " does not exist in " + nodePath + " (points " + std::to_string(firstIndex) + " to " +
                         std::to_string(lastIndex) + ")");
      }
      mesh.Tetrahedra(Eigen::Index(t), c) = static_cast<int>(node - firstIndex);
    }
    if (attributes > 0)
    {
      const double region = ParseTetGenReal(elePath, line, 5, "region attribute");
      if (std::abs(region) > 1e9)
      {
        throw InputError(Where(elePath, line, 5) + ": region attribute " + line.Fields[5].substr(0, 40) +
                         " is out of range");
      }
      mesh.Regions(Eigen::Index(t)) = static_cast<int>(std::lround(region));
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
