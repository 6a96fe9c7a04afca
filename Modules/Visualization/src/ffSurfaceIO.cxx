#include "ffSurfaceIO.h"
#include "ffCSVFields.h"
#include "ffFileExtension.h"
#include "ffInputError.h"
#include "ffSurfaceTextFiles.h"
#include "ffSurfaceValidation.h"
#include "ffTemporaryFiles.h"
#include "ffVTKMessages.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkOBJReader.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <numeric>
#include <random>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace foldfree
{

namespace
{

using detail::VTKMessages;
using detail::VTKOutputCapture;

enum class SurfaceFormat
{
  OFF,
  STL,
  PLY,
  OBJ,
  VTP
};

SurfaceFormat
FormatOf(const std::string & path)
{
  const std::string extension = LowerCaseExtension(path);
  if (extension == ".off")
  {
    return SurfaceFormat::OFF;
  }
  if (extension == ".stl")
  {
    return SurfaceFormat::STL;
  }
  if (extension == ".ply")
  {
    return SurfaceFormat::PLY;
  }
  if (extension == ".obj")
  {
    return SurfaceFormat::OBJ;
  }
  if (extension == ".vtp")
  {
    return SurfaceFormat::VTP;
  }
  throw InputError(
    path + ": " +
    (extension.empty() ? std::string("no file extension") : "unknown surface file extension '" + extension + "'") +
    "; supported: .off, .stl, .ply, .obj, .vtp");
}

void
CheckReadable(const std::string & path)
{
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status))
  {
    throw InputError(path + ": the file does not exist");
  }
  if (!std::filesystem::is_regular_file(status))
  {
    throw InputError(path + ": not a regular file");
  }
  if (!std::ifstream(path, std::ios::binary))
  {
    throw InputError(path + ": the file cannot be opened for reading (permissions?)");
  }
}

/** vtkOBJReader reads a coordinate it cannot parse ("abc", "nan") as 0, skips face indices out of range without a word,
 * and crashes on texture or normal indices it cannot pair up ("f 1/ 2/ 3/", "f 1 2/ 3", "f 1/1 2/1 3/1" with no `vt`).
 * So every `v`, `vt`, `vn` value and every `f`, `l`, `p` index is checked here, naming the 1-based line, and what VTK
 * reads is a canonical copy: `v x y z` with the file's own digits and elements of absolute vertex indices only. Texture
 * coordinates, normals, colours, groups and materials are not part of a TriangleSurface, so none of VTK's code for
 * them runs on hostile input. */
std::string
CanonicalOBJText(const std::string & path, const std::string & contents)
{
  std::istringstream file(contents);
  std::string canonical;
  canonical.reserve(contents.size());
  std::string line;
  std::size_t number = 0;
  // Elements defined so far: vertices, texture coordinates, normals.
  std::array<long long, 3> counts{ 0, 0, 0 };
  const auto fail = [&](const std::string & message)
  { throw InputError(path + " line " + std::to_string(number) + ": " + message); };
  std::vector<std::string> fields;
  while (std::getline(file, line))
  {
    ++number;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    fields.clear();
    std::size_t at = 0;
    while (at < line.size())
    {
      while (at < line.size() && std::isspace(static_cast<unsigned char>(line[at])))
      {
        ++at;
      }
      const std::size_t begin = at;
      while (at < line.size() && !std::isspace(static_cast<unsigned char>(line[at])))
      {
        ++at;
      }
      if (at > begin)
      {
        fields.push_back(line.substr(begin, at - begin));
      }
    }
    if (fields.empty() || fields[0][0] == '#')
    {
      continue;
    }
    const std::string & key = fields[0];
    if (fields.back() == "\\")
    {
      fail("a line continued with '\\' is not supported: write each element on one line");
    }
    if (key == "v" || key == "vt" || key == "vn")
    {
      const std::size_t needed = key == "vt" ? 2 : 3;
      if (fields.size() < needed + 1)
      {
        fail("'" + key + "' needs " + std::to_string(needed) + " numbers, found " + std::to_string(fields.size() - 1));
      }
      for (std::size_t k = 1; k < fields.size(); ++k)
      {
        char * end = nullptr;
        const double value = std::strtod(fields[k].c_str(), &end);
        if (end == fields[k].c_str() || *end != '\0' || !std::isfinite(value))
        {
          fail("'" + fields[k].substr(0, 40) + "' (value " + std::to_string(k) + " of '" + key +
               "') is not a finite number");
        }
      }
      ++counts[key == "v" ? 0 : (key == "vt" ? 1 : 2)];
      if (key == "v")
      {
        canonical += "v " + fields[1] + ' ' + fields[2] + ' ' + fields[3] + '\n';
      }
    }
    else if (key == "f" || key == "l" || key == "p")
    {
      const std::size_t fewest = key == "f" ? 3 : (key == "l" ? 2 : 1);
      if (fields.size() < fewest + 1)
      {
        fail("'" + key + "' needs at least " + std::to_string(fewest) + " vertices, found " +
             std::to_string(fields.size() - 1));
      }
      canonical += key;
      // The corners of one element all take the same form: v, v/vt, v//vn or v/vt/vn (bit 1: vt, bit 2: vn).
      int elementForm = -1;
      for (std::size_t k = 1; k < fields.size(); ++k)
      {
        const std::string & corner = fields[k];
        const auto malformed = [&]()
        { fail("face index '" + corner.substr(0, 40) + "' is not an integer (or v/vt, v//vn, v/vt/vn of integers)"); };
        std::array<std::string, 3> parts;
        std::size_t partCount = 0;
        std::size_t begin = 0;
        while (true)
        {
          const std::size_t slash = corner.find('/', begin);
          if (partCount == 3)
          {
            malformed();
          }
          parts[partCount++] = corner.substr(begin, slash == std::string::npos ? std::string::npos : slash - begin);
          if (slash == std::string::npos)
          {
            break;
          }
          begin = slash + 1;
        }
        // "1/" and "1/2/" end in a slash, "1//" has neither; only the middle part may be empty, and only before a
        // normal.
        if (parts[0].empty() || (partCount >= 2 && parts[partCount - 1].empty()))
        {
          malformed();
        }
        const int form = (partCount >= 2 && !parts[1].empty() ? 1 : 0) | (partCount == 3 ? 2 : 0);
        if (elementForm >= 0 && form != elementForm)
        {
          fail("corner '" + corner.substr(0, 40) +
               "' mixes forms: every corner of one element must be v, v/vt, v//vn "
               "or v/vt/vn alike");
        }
        elementForm = form;
        long long vertex = 0;
        for (std::size_t part = 0; part < partCount; ++part)
        {
          if (parts[part].empty())
          {
            continue; // v//vn
          }
          char * end = nullptr;
          errno = 0;
          const long long index = std::strtoll(parts[part].c_str(), &end, 10);
          if (end == parts[part].c_str() || *end != '\0' || errno == ERANGE)
          {
            malformed();
          }
          const long long defined = counts[part];
          const char * const what[] = { "vertex", "texture coordinate", "normal" };
          if (index == 0 || index > defined || index < -defined)
          {
            fail("face index " + std::to_string(index) + " refers to no " + what[part] + " (" +
                 std::to_string(defined) + " so far; OBJ indices start at 1, negative ones count back from the last)");
          }
          if (part == 0)
          {
            vertex = index > 0 ? index : defined + 1 + index; // a negative index counts back from the last vertex
          }
        }
        canonical += ' ' + std::to_string(vertex);
      }
      canonical += '\n';
    }
  }
  return canonical;
}

/** vtkSTLReader reads a file that begins with "solid" as ASCII and, when that fails, as binary, allocating the
 * triangle count found at byte 80 whatever the file's size (a damaged ASCII file asked for 16 GB; so did one whose
 * only fault was a form feed between "facet" and "normal"). So an ASCII STL is checked here against the grammar
 * (solid; facet normal, outer loop, three vertex lines, endloop, endfacet; endsolid), with finite numbers, and what
 * VTK reads is a canonical copy (one solid, one keyword per line, single spaces, every number printed back to 17
 * digits) its parser cannot fail on; a binary one must hold the 50 bytes of every triangle its count declares and is
 * read as it is (the returned text is then empty). */
std::string
CanonicalSTLText(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  std::error_code error;
  const auto bytes = std::filesystem::file_size(path, error);
  unsigned char head[84] = {};
  file.read(reinterpret_cast<char *>(head), sizeof(head));
  const bool counted = !error && bytes >= 84 && file.gcount() == 84;
  const std::uint64_t triangles = std::uint64_t(head[80]) | std::uint64_t(head[81]) << 8 |
                                  std::uint64_t(head[82]) << 16 | std::uint64_t(head[83]) << 24;
  // Some exporters begin a binary file's header with "solid" too: its size then tells.
  if (counted && 84 + 50 * triangles == bytes)
  {
    return {};
  }
  file.clear();
  file.seekg(0);
  std::string line;
  std::getline(file, line);
  std::string first;
  std::istringstream(line) >> first;
  const auto holdsNUL = [](const std::string & text) { return text.find('\0') != std::string::npos; };
  if (LowerCase(first) == "solid" && holdsNUL(line))
  {
    // vtkSTLReader would fail the ASCII parse and fall back to binary with the count at byte 80 (a fuzzed 125-byte
    // file asked for 11 GB).
    throw InputError(path + " line 1: a NUL byte in an ASCII STL file (a binary STL must not begin with 'solid')");
  }
  if (LowerCase(first) != "solid")
  {
    if (!counted)
    {
      throw InputError(path + ": a binary STL file holds an 80-byte header and a triangle count: this one has " +
                       std::to_string(error ? 0 : bytes) + " bytes (an ASCII STL begins with 'solid')");
    }
    throw InputError(path + ": the binary STL declares " + std::to_string(triangles) + " triangles but holds " +
                     std::to_string(bytes - 84) + " bytes after its header, not 50 per triangle (truncated?)");
  }
  // The ASCII grammar, one keyword per line; `expected` is the state of the grammar.
  enum class Expect
  {
    SolidOrEnd,
    FacetOrEndSolid,
    OuterLoop,
    Vertex,
    EndLoop,
    EndFacet
  };
  Expect expected = Expect::FacetOrEndSolid;
  int vertices = 0;
  std::size_t facets = 0;
  std::size_t number = 1;
  const auto fail = [&](const std::string & message)
  { throw InputError(path + " line " + std::to_string(number) + ": " + message); };
  std::string canonical = "solid\n";
  const auto numbers = [&](std::istringstream & words, int count, const std::string & what)
  {
    canonical += what;
    for (int i = 0; i < count; ++i)
    {
      std::string word;
      words >> word;
      char * end = nullptr;
      const double value = std::strtod(word.c_str(), &end);
      if (word.empty() || *end != '\0' || !std::isfinite(value))
      {
        fail(what + " needs " + std::to_string(count) + " finite numbers ('" + word.substr(0, 40) + "')");
      }
      char printed[32];
      std::snprintf(printed, sizeof(printed), " %.17g", value);
      canonical += printed;
    }
    canonical += '\n';
    std::string extra;
    if (words >> extra)
    {
      fail("unexpected '" + extra.substr(0, 40) + "' after the " + what);
    }
  };
  while (std::getline(file, line))
  {
    ++number;
    if (std::any_of(line.begin(), line.end(), [](char c) { return c == '\0'; }))
    {
      fail("a NUL byte in an ASCII STL file (a binary STL must not begin with 'solid')");
    }
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword))
    {
      continue;
    }
    keyword = LowerCase(keyword);
    std::string second;
    switch (expected)
    {
      case Expect::SolidOrEnd:
        if (keyword != "solid")
        {
          fail("expected 'solid', found '" + keyword.substr(0, 40) + "'");
        }
        expected = Expect::FacetOrEndSolid;
        break;
      case Expect::FacetOrEndSolid:
        if (keyword == "endsolid")
        {
          expected = Expect::SolidOrEnd;
          break;
        }
        if (keyword == "color")
        {
          break;
        }
        if (keyword != "facet" || !(words >> second) || LowerCase(second) != "normal")
        {
          fail("expected 'facet normal NX NY NZ' or 'endsolid', found '" + keyword.substr(0, 40) + "'");
        }
        numbers(words, 3, "facet normal");
        ++facets;
        expected = Expect::OuterLoop;
        break;
      case Expect::OuterLoop:
        if (keyword != "outer" || !(words >> second) || LowerCase(second) != "loop")
        {
          fail("expected 'outer loop', found '" + keyword.substr(0, 40) + "'");
        }
        canonical += "outer loop\n";
        expected = Expect::Vertex;
        vertices = 0;
        break;
      case Expect::Vertex:
        if (keyword != "vertex")
        {
          fail("expected 'vertex X Y Z' (3 per facet), found '" + keyword.substr(0, 40) + "'");
        }
        numbers(words, 3, "vertex");
        expected = ++vertices == 3 ? Expect::EndLoop : Expect::Vertex;
        break;
      case Expect::EndLoop:
        if (keyword != "endloop")
        {
          fail("expected 'endloop' after 3 vertices, found '" + keyword.substr(0, 40) + "'");
        }
        canonical += "endloop\n";
        expected = Expect::EndFacet;
        break;
      case Expect::EndFacet:
        if (keyword != "endfacet")
        {
          fail("expected 'endfacet', found '" + keyword.substr(0, 40) + "'");
        }
        canonical += "endfacet\n";
        expected = Expect::FacetOrEndSolid;
        break;
    }
  }
  if (expected != Expect::SolidOrEnd)
  {
    throw InputError(path + ": the ASCII STL ends before its 'endsolid' (truncated?)");
  }
  if (facets == 0)
  {
    // Also what VTK's ASCII parser refuses before it falls back to reading the file as binary.
    throw InputError(path + ": the ASCII STL holds no facet");
  }
  return canonical + "endsolid\n";
}

/** Runs `reader` on `path`, throwing InputError with VTK's own message on failure. */
template <typename TReader>
vtkSmartPointer<vtkPolyData>
RunReader(TReader * reader, const std::string & path, VTKMessages * messages)
{
  messages->Watch(reader);
  reader->SetFileName(path.c_str());
  const VTKOutputCapture capture;
  reader->Update();
  if (messages->Failed() || !capture.Errors().empty())
  {
    // The reader's own words first; the errors of the objects inside it often say what it did not.
    const std::string inner = capture.Errors().empty() ? std::string() : capture.Errors().front();
    throw InputError(path + ": " +
                     (messages->Empty() ? (inner.empty() ? messages->Summary() : inner)
                                        : messages->Summary() + (inner.empty() ? "" : "; " + inner)));
  }
  return reader->GetOutput();
}

/** vtkXMLPolyDataReader trusts the counts in a file's tags: NumberOfComponents="-3" made it resize a vector to a
 * negative size (std::length_error through code that cannot pass it on: the process aborted), and a count of
 * points or cells is allocated before any data is read. Every tag before the appended data is checked here:
 * NumberOfComponents is an integer in 1..1024, every other NumberOf... a non-negative integer no larger than the
 * file could hold (a value takes at least a byte; zlib, LZ4 and LZMA expand at most about 1,100 times), so what VTK
 * allocates stays within a few hundred times the file's size. */
void
CheckVTPCounts(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::size_t appended = bytes.find("<AppendedData");
  const std::string tags = bytes.substr(0, appended);
  const bool compressed = tags.find("compressor=") != std::string::npos;
  const unsigned long long largest = (compressed ? 1100ULL : 1ULL) * bytes.size() + 16;
  std::size_t at = 0;
  while ((at = tags.find('<', at)) != std::string::npos)
  {
    const std::size_t end = tags.find('>', at);
    const std::string tag = tags.substr(at, end == std::string::npos ? std::string::npos : end - at);
    at = end == std::string::npos ? tags.size() : end;
    const std::string name = tag.substr(1, tag.find_first_of(" \t\r\n/>", 1) - 1);
    for (std::size_t attribute = tag.find("NumberOf"); attribute != std::string::npos;
         attribute = tag.find("NumberOf", attribute + 1))
    {
      const std::size_t equals = tag.find('=', attribute);
      const std::size_t open = tag.find_first_of("\"'", equals);
      if (equals == std::string::npos || open == std::string::npos)
      {
        break; // not an attribute: VTK's XML parser says what is wrong
      }
      const std::string key = tag.substr(attribute, tag.find_first_of(" \t\r\n=", attribute) - attribute);
      const std::size_t close = tag.find(tag[open], open + 1);
      const std::string value = tag.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
      const bool components = key == "NumberOfComponents";
      const auto refuse = [&](const std::string & why)
      {
        throw InputError(path + ": <" + name.substr(0, 40) + "> " + key.substr(0, 40) + "=\"" + value.substr(0, 40) +
                         "\": " + why);
      };
      char * stop = nullptr;
      errno = 0;
      const long long count = std::strtoll(value.c_str(), &stop, 10);
      if (value.empty() || stop == value.c_str() || *stop != '\0' || errno == ERANGE)
      {
        refuse("not an integer");
      }
      if (components && (count < 1 || count > 1024))
      {
        refuse("the number of components must be 1 to 1024");
      }
      if (!components && count < 0)
      {
        refuse("a count cannot be negative");
      }
      if (!components && static_cast<unsigned long long>(count) > largest)
      {
        refuse("more than a file of " + std::to_string(bytes.size()) + " bytes can hold" +
               (compressed ? " compressed" : ""));
      }
      attribute = close == std::string::npos ? tag.size() : close;
    }
  }
}

/** Runs `reader` on `text`, the canonical copy of `path` its checks wrote, saved in the temporary folder (not the
 * input's, which may be read-only) and removed afterwards; errors name `path`. */
template <typename TReader>
vtkSmartPointer<vtkPolyData>
RunReaderOnCopy(TReader * reader, const std::string & path, const std::string & text, VTKMessages * messages)
{
  const std::filesystem::path copy =
    std::filesystem::temp_directory_path() /
    ("foldfree-surface-" + std::to_string(::getpid()) + "-" + std::filesystem::path(path).filename().string());
  RegisterTemporaryFile(copy.string());
  const auto removeCopy = [&copy]()
  {
    std::error_code ignored;
    std::filesystem::remove(copy, ignored);
    UnregisterTemporaryFile(copy.string());
  };
  std::ofstream(copy, std::ios::binary) << text;
  try
  {
    auto data = RunReader(reader, copy.string(), messages);
    removeCopy();
    return data;
  }
  catch (const InputError & error)
  {
    removeCopy();
    std::string message = error.what();
    message.replace(0, copy.string().size(), path);
    throw InputError(message);
  }
}

vtkSmartPointer<vtkPolyData>
ReadPolyData(const std::string & path, SurfaceFormat format)
{
  const auto messages = vtkSmartPointer<VTKMessages>::New();
  switch (format)
  {
    case SurfaceFormat::STL:
    {
      const std::string canonical = CanonicalSTLText(path);
      const auto reader = vtkSmartPointer<vtkSTLReader>::New();
      reader->MergingOn();
      reader->ScalarTagsOff();
      return canonical.empty() ? RunReader(reader.Get(), path, messages)
                               : RunReaderOnCopy(reader.Get(), path, canonical, messages);
    }
    case SurfaceFormat::OBJ:
    {
      std::string text;
      const std::string problem = ReadTableFile(path, text);
      if (!problem.empty())
      {
        throw InputError(path + ": " + problem);
      }
      // The canonical copy has no byte order mark and LF line ends too, which vtkOBJReader needs.
      const auto reader = vtkSmartPointer<vtkOBJReader>::New();
      return RunReaderOnCopy(reader.Get(), path, CanonicalOBJText(path, text), messages);
    }
    case SurfaceFormat::VTP:
    {
      CheckVTPCounts(path);
      const auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
      reader->SetParserErrorObserver(messages);
      reader->SetReaderErrorObserver(messages);
      return RunReader(reader.Get(), path, messages);
    }
    case SurfaceFormat::OFF:
    case SurfaceFormat::PLY:
      break; // read by FoldFree's own readers
  }
  throw InputError(path + ": no VTK reader for this format");
}

/** The numeric arrays of `data` (string and other non-numeric arrays are skipped), one row per entry of `rows`. */
std::vector<NamedArray>
ReadArrays(vtkFieldData * data, const std::vector<vtkIdType> & rows, vtkIdType tupleCount, const std::string & path)
{
  std::vector<NamedArray> arrays;
  for (int a = 0; a < data->GetNumberOfArrays(); ++a)
  {
    vtkDataArray * array = data->GetArray(a);
    if (!array)
    {
      continue;
    }
    const std::string name = array->GetName() ? array->GetName() : "Unnamed" + std::to_string(a);
    if (array->GetNumberOfTuples() != tupleCount)
    {
      throw InputError(path + ": array '" + name + "' has " + std::to_string(array->GetNumberOfTuples()) +
                       " tuples where " + std::to_string(tupleCount) + " are needed");
    }
    NamedArray named{ name, Eigen::MatrixXd(static_cast<Eigen::Index>(rows.size()), array->GetNumberOfComponents()) };
    for (std::size_t r = 0; r < rows.size(); ++r)
    {
      for (int c = 0; c < array->GetNumberOfComponents(); ++c)
      {
        named.Values(static_cast<Eigen::Index>(r), c) = array->GetComponent(rows[r], c);
      }
    }
    arrays.push_back(std::move(named));
  }
  return arrays;
}

TriangleSurface
FromPolyData(vtkPolyData * data, const std::string & path, bool withArrays)
{
  for (const auto & [count, kind] :
       { std::pair{ data->GetNumberOfVerts(), "vertex" }, std::pair{ data->GetNumberOfLines(), "line" } })
  {
    if (count > 0)
    {
      throw InputError(path + ": holds " + std::to_string(count) + " " + kind +
                       " cell(s); only triangle surfaces are read (vertex and line cells are refused rather than "
                       "dropped)");
    }
  }
  const vtkIdType pointCount = data->GetNumberOfPoints();
  if (pointCount > INT_MAX)
  {
    throw InputError(path + ": too many points (" + std::to_string(pointCount) + ")");
  }
  TriangleSurface surface;
  surface.Vertices.resize(pointCount, 3);
  for (vtkIdType p = 0; p < pointCount; ++p)
  {
    double point[3];
    data->GetPoint(p, point);
    if (!std::isfinite(point[0]) || !std::isfinite(point[1]) || !std::isfinite(point[2]))
    {
      throw InputError(path + ": point " + std::to_string(p) + " has a non-finite coordinate (NaN or Inf)");
    }
    surface.Vertices.row(p) << point[0], point[1], point[2];
  }

  // Triangles and, for the cell arrays, the cell each came from (polygons first, then strips, as vtkPolyData numbers
  // its cells once vertex and line cells are excluded).
  std::vector<std::array<vtkIdType, 3>> triangles;
  std::vector<vtkIdType> sourceCells;
  const auto checkIds = [&](const char * kind, vtkIdType cell, vtkIdType count, const vtkIdType * ids)
  {
    for (vtkIdType i = 0; i < count; ++i)
    {
      if (ids[i] < 0 || ids[i] >= pointCount)
      {
        throw InputError(path + ": " + kind + " " + std::to_string(cell) + " refers to point " +
                         std::to_string(ids[i]) + ", but the file has " + std::to_string(pointCount) + " points");
      }
    }
  };
  {
    const auto iterator = vtk::TakeSmartPointer(data->GetPolys()->NewIterator());
    for (iterator->GoToFirstCell(); !iterator->IsDoneWithTraversal(); iterator->GoToNextCell())
    {
      vtkIdType count = 0;
      const vtkIdType * ids = nullptr;
      iterator->GetCurrentCell(count, ids);
      const vtkIdType cell = iterator->GetCurrentCellId();
      if (count != 3)
      {
        throw InputError(path + ": polygon " + std::to_string(cell) + " has " + std::to_string(count) +
                         " corners; only triangles are supported (triangulate the surface first)");
      }
      checkIds("polygon", cell, count, ids);
      triangles.push_back({ ids[0], ids[1], ids[2] });
      sourceCells.push_back(cell);
    }
  }
  {
    // A strip of n points holds the triangles (k, k+1, k+2), every second one reversed to keep one orientation;
    // the degenerate triangles strips use to turn corners are dropped.
    const vtkIdType polygonCount = data->GetNumberOfPolys();
    const auto iterator = vtk::TakeSmartPointer(data->GetStrips()->NewIterator());
    for (iterator->GoToFirstCell(); !iterator->IsDoneWithTraversal(); iterator->GoToNextCell())
    {
      vtkIdType count = 0;
      const vtkIdType * ids = nullptr;
      iterator->GetCurrentCell(count, ids);
      const vtkIdType strip = iterator->GetCurrentCellId();
      checkIds("triangle strip", strip, count, ids);
      for (vtkIdType k = 0; k + 2 < count; ++k)
      {
        const std::array<vtkIdType, 3> triangle = k % 2 == 0
                                                    ? std::array<vtkIdType, 3>{ ids[k], ids[k + 1], ids[k + 2] }
                                                    : std::array<vtkIdType, 3>{ ids[k + 1], ids[k], ids[k + 2] };
        if (triangle[0] != triangle[1] && triangle[1] != triangle[2] && triangle[2] != triangle[0])
        {
          triangles.push_back(triangle);
          sourceCells.push_back(polygonCount + strip);
        }
      }
    }
  }
  if (triangles.empty())
  {
    throw InputError(path + ": no triangles (" + std::to_string(pointCount) + " points)");
  }
  surface.Triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      surface.Triangles(static_cast<Eigen::Index>(t), c) = static_cast<int>(triangles[t][static_cast<std::size_t>(c)]);
    }
  }
  if (withArrays)
  {
    std::vector<vtkIdType> pointRows(static_cast<std::size_t>(pointCount));
    std::iota(pointRows.begin(), pointRows.end(), vtkIdType{ 0 });
    surface.PointData = ReadArrays(data->GetPointData(), pointRows, pointCount, path);
    surface.CellData = ReadArrays(data->GetCellData(), sourceCells, data->GetNumberOfCells(), path);
  }
  return surface;
}

vtkSmartPointer<vtkPolyData>
ToPolyData(const TriangleSurface & surface, bool withArrays)
{
  const auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(surface.Vertices.rows());
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    points->SetPoint(v, surface.Vertices(v, 0), surface.Vertices(v, 1), surface.Vertices(v, 2));
  }
  const auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  const auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(surface.Triangles.rows() + 1);
  connectivity->SetNumberOfValues(3 * surface.Triangles.rows());
  for (Eigen::Index t = 0; t <= surface.Triangles.rows(); ++t)
  {
    offsets->SetValue(t, 3 * t);
  }
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      connectivity->SetValue(3 * t + c, surface.Triangles(t, c));
    }
  }
  const auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->SetData(offsets, connectivity);
  const auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetPolys(polys);
  if (withArrays)
  {
    const auto addArrays = [](const std::vector<NamedArray> & arrays, vtkFieldData * target)
    {
      for (const NamedArray & named : arrays)
      {
        const auto array = vtkSmartPointer<vtkDoubleArray>::New();
        array->SetName(named.Name.c_str());
        array->SetNumberOfComponents(static_cast<int>(named.Values.cols()));
        array->SetNumberOfTuples(named.Values.rows());
        for (Eigen::Index r = 0; r < named.Values.rows(); ++r)
        {
          for (Eigen::Index c = 0; c < named.Values.cols(); ++c)
          {
            array->SetComponent(r, static_cast<int>(c), named.Values(r, c));
          }
        }
        target->AddArray(array);
      }
    };
    addArrays(surface.PointData, data->GetPointData());
    addArrays(surface.CellData, data->GetCellData());
  }
  return data;
}

template <typename TWriter>
void
RunWriter(TWriter * writer, vtkPolyData * data, const std::string & temporaryPath, const std::string & path)
{
  const auto messages = vtkSmartPointer<VTKMessages>::New();
  messages->Watch(writer);
  writer->SetInputData(data);
  writer->SetFileName(temporaryPath.c_str());
  const int written = writer->Write();
  if (written != 1 || writer->GetErrorCode() != 0 || messages->Failed())
  {
    throw InputError(path + ": writing failed: " + messages->Summary());
  }
}

void
WriteText(const std::string & temporaryPath,
          const std::string & path,
          void (*write)(std::ostream &, const TriangleSurface &),
          const TriangleSurface & surface)
{
  std::ofstream stream(temporaryPath, std::ios::binary | std::ios::trunc);
  write(stream, surface);
  stream.close();
  if (!stream)
  {
    throw InputError(path + ": writing failed (disk full?)");
  }
}

/** Removes the temporary file unless Keep() was called: no partial output survives a failure. */
class TemporaryFile
{
public:
  explicit TemporaryFile(std::filesystem::path path) : m_Path(std::move(path))
  {
    RegisterTemporaryFile(m_Path.string());
  }
  ~TemporaryFile()
  {
    if (!m_Kept)
    {
      std::error_code ignored;
      std::filesystem::remove(m_Path, ignored);
    }
    UnregisterTemporaryFile(m_Path.string());
  }
  TemporaryFile(const TemporaryFile &) = delete;
  TemporaryFile &
  operator=(const TemporaryFile &) = delete;

  const std::filesystem::path &
  Path() const
  {
    return m_Path;
  }
  void
  Keep()
  {
    m_Kept = true;
  }

private:
  std::filesystem::path m_Path;
  bool m_Kept{ false };
};

} // namespace

TriangleSurface
ReadSurface(const std::string & path)
{
  const SurfaceFormat format = FormatOf(path);
  CheckReadable(path);
  TriangleSurface surface = format == SurfaceFormat::OFF ? detail::ReadOFF(path)
                            : format == SurfaceFormat::PLY
                              ? detail::ReadPLY(path)
                              : FromPolyData(ReadPolyData(path, format), path, format == SurfaceFormat::VTP);
  detail::ValidateSurfaceGeometry(surface, path);
  return surface;
}

void
WriteSurface(const std::string & path, const TriangleSurface & surface)
{
  const SurfaceFormat format = FormatOf(path);
  detail::ValidateSurface(surface, path);
  if (surface.Triangles.rows() == 0)
  {
    throw InputError(path + ": the surface has no triangles");
  }
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
  {
    throw InputError(path + ": the folder '" + folder.string() + "' does not exist");
  }
  // Same folder (so the rename cannot cross file systems) and same extension (so nothing that looks at the name
  // mistakes the format), under a name no other writer uses.
  std::random_device random;
  TemporaryFile temporary(folder /
                          (target.stem().string() + ".tmp-" + std::to_string(random()) + target.extension().string()));
  const std::string temporaryPath = temporary.Path().string();
  if (!std::ofstream(temporaryPath, std::ios::binary | std::ios::trunc))
  {
    throw InputError(path + ": cannot create a file in the folder '" + folder.string() + "' (permissions?)");
  }
  switch (format)
  {
    case SurfaceFormat::OFF:
      WriteText(temporaryPath, path, detail::WriteOFF, surface);
      break;
    case SurfaceFormat::OBJ:
      WriteText(temporaryPath, path, detail::WriteOBJ, surface);
      break;
    case SurfaceFormat::STL:
    {
      const auto writer = vtkSmartPointer<vtkSTLWriter>::New();
      writer->SetFileTypeToBinary();
      RunWriter(writer.Get(), ToPolyData(surface, false), temporaryPath, path);
      break;
    }
    case SurfaceFormat::PLY:
    {
      const auto writer = vtkSmartPointer<vtkPLYWriter>::New();
      writer->SetFileTypeToBinary();
      RunWriter(writer.Get(), ToPolyData(surface, false), temporaryPath, path);
      break;
    }
    case SurfaceFormat::VTP:
    {
      const auto writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
      writer->SetDataModeToAppended();
      writer->EncodeAppendedDataOff();
      writer->SetHeaderTypeToUInt64();
      RunWriter(writer.Get(), ToPolyData(surface, true), temporaryPath, path);
      break;
    }
  }
  // VTK's writers report a full disk at most as a console message: the file is measured before it replaces anything.
  const auto bytes = std::filesystem::file_size(temporary.Path(), error);
  // Binary STL has a fixed size; a VTK XML file (zlib-compressed data) must end with its closing tag.
  const double minimum = format == SurfaceFormat::STL ? 84.0 + 50.0 * double(surface.Triangles.rows()) : 1.0;
  if (error || double(bytes) < minimum)
  {
    throw InputError(path + ": writing failed: the file holds " + std::to_string(error ? 0 : bytes) +
                     " bytes where at least " + std::to_string(std::uint64_t(minimum)) + " are needed (disk full?)");
  }
  if (format == SurfaceFormat::VTP)
  {
    std::ifstream written(temporaryPath, std::ios::binary);
    written.seekg(-32, std::ios::end);
    const std::string tail((std::istreambuf_iterator<char>(written)), std::istreambuf_iterator<char>());
    if (tail.find("</VTKFile>") == std::string::npos)
    {
      throw InputError(path + ": writing failed: the file ends before its closing </VTKFile> tag (disk full?)");
    }
  }
  if (format == SurfaceFormat::PLY)
  {
    try
    {
      const TriangleSurface written = detail::ReadPLY(temporaryPath);
      if (written.Vertices.rows() != surface.Vertices.rows() || written.Triangles.rows() != surface.Triangles.rows())
      {
        throw InputError("it reads back with other counts");
      }
    }
    catch (const InputError &)
    {
      throw InputError(path + ": writing failed: the file does not read back whole (disk full?)");
    }
  }
  std::filesystem::rename(temporary.Path(), target, error);
  if (error)
  {
    throw InputError(path + ": cannot move the written file into place: " + error.message());
  }
  temporary.Keep();
}

} // namespace foldfree
