// The PLY reader (declared in ffSurfaceTextFiles.h). vtkPLYReader dereferences a null pointer on a header it does not
// expect and on an ASCII line with fewer numbers than properties, and allocates whatever count a header declares: the
// format is read here instead, every count bounded by the file's size before anything is allocated.
#include "ffCSVFields.h"
#include "ffInputError.h"
#include "ffInputFileCheck.h"
#include "ffSurfaceTextFiles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace foldfree::detail
{

namespace
{

struct PLYProperty
{
  std::string Name;
  std::string Type;      // the value type (of the entries, for a list)
  std::string CountType; // a list's count type; "" for a scalar
};

struct PLYElement
{
  std::string Name;
  std::uint64_t Count{ 0 };
  std::vector<PLYProperty> Properties;
};

enum class PLYFormat
{
  ASCII,
  BinaryLittleEndian,
  BinaryBigEndian
};

const std::map<std::string, int> &
PLYTypeSizes()
{
  static const std::map<std::string, int> sizes = {
    { "char", 1 },  { "uchar", 1 },   { "int8", 1 },   { "uint8", 1 },  { "short", 2 }, { "ushort", 2 },
    { "int16", 2 }, { "uint16", 2 },  { "int", 4 },    { "uint", 4 },   { "int32", 4 }, { "uint32", 4 },
    { "float", 4 }, { "float32", 4 }, { "double", 8 }, { "float64", 8 }
  };
  return sizes;
}

/** `value` as a message shows it: whole numbers exactly up to 1e15, larger ones in scientific notation (a file's
 * number may be 1e46, which no integer type holds). */
std::string
NumberText(double value)
{
  std::ostringstream text;
  text << std::setprecision(15) << value;
  return text.str();
}

bool
IsIntegerType(const std::string & type)
{
  return type != "float" && type != "float32" && type != "double" && type != "float64";
}

/** Decodes one binary value of `type` (PLY's names) in the file's byte order. */
double
DecodeBinary(const unsigned char * bytes, const std::string & type, bool bigEndian)
{
  const int size = PLYTypeSizes().at(type);
  unsigned char raw[8];
  std::memcpy(raw, bytes, std::size_t(size));
  if (bigEndian)
  {
    std::reverse(raw, raw + size);
  }
  const auto as = [&raw](auto value)
  {
    std::memcpy(&value, raw, sizeof(value));
    return double(value);
  };
  if (type == "char" || type == "int8")
    return as(std::int8_t{});
  if (type == "uchar" || type == "uint8")
    return as(std::uint8_t{});
  if (type == "short" || type == "int16")
    return as(std::int16_t{});
  if (type == "ushort" || type == "uint16")
    return as(std::uint16_t{});
  if (type == "int" || type == "int32")
    return as(std::int32_t{});
  if (type == "uint" || type == "uint32")
    return as(std::uint32_t{});
  if (type == "float" || type == "float32")
    return as(float{});
  return as(double{});
}

/** The header: the PLY grammar line by line, the elements in file order, and where the body begins. */
std::vector<PLYElement>
ReadPLYHeader(std::istream & file, const std::string & path, PLYFormat & format, std::size_t & lines)
{
  std::vector<PLYElement> elements;
  std::set<std::string> names;
  bool formatSeen = false;
  std::string line;
  const auto fail = [&](const std::string & message)
  { throw InputError(path + " line " + std::to_string(lines) + ": " + message); };
  while (lines < 100000 && std::getline(file, line))
  {
    ++lines;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (std::any_of(line.begin(), line.end(), [](char c) { return static_cast<unsigned char>(c) < 32 && c != '\t'; }))
    {
      fail("the PLY header holds a control character");
    }
    std::istringstream stream(line);
    std::vector<std::string> word;
    for (std::string w; stream >> w;)
    {
      word.push_back(w);
    }
    const std::string keyword = word.empty() ? std::string() : word[0];
    if (lines == 1)
    {
      if (line != "ply")
      {
        fail("not a PLY file: it does not begin with the line 'ply'");
      }
      continue;
    }
    if (keyword == "comment" || keyword == "obj_info")
    {
      continue;
    }
    if (!formatSeen)
    {
      if (keyword != "format" || word.size() != 3 || word[2] != "1.0" ||
          (word[1] != "ascii" && word[1] != "binary_little_endian" && word[1] != "binary_big_endian"))
      {
        fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0' after 'ply'");
      }
      format = word[1] == "ascii"                  ? PLYFormat::ASCII
               : word[1] == "binary_little_endian" ? PLYFormat::BinaryLittleEndian
                                                   : PLYFormat::BinaryBigEndian;
      formatSeen = true;
    }
    else if (keyword == "element")
    {
      char * end = nullptr;
      const double count = word.size() == 3 ? std::strtod(word[2].c_str(), &end) : -1.0;
      if (word.size() != 3 || *end != '\0' || !(count >= 0.0) || count > 4e9 || count != std::floor(count))
      {
        fail("expected 'element NAME COUNT' with a whole count below 4e9");
      }
      if (!names.insert(word[1]).second)
      {
        fail("element '" + word[1] + "' is declared twice");
      }
      elements.push_back({ word[1], std::uint64_t(count), {} });
    }
    else if (keyword == "property")
    {
      if (elements.empty())
      {
        fail("a property before any element");
      }
      const bool list = word.size() >= 2 && word[1] == "list";
      if (word.size() != (list ? 5u : 3u) || PLYTypeSizes().count(word[list ? 3 : 1]) == 0 ||
          (list && (PLYTypeSizes().count(word[2]) == 0 || !IsIntegerType(word[2]))))
      {
        fail("expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME' with PLY types (char, uchar, "
             "short, ushort, int, uint, float, double, or int8 ... float64; an integer COUNT_TYPE)");
      }
      elements.back().Properties.push_back({ word.back(), word[list ? 3 : 1], list ? word[2] : std::string() });
    }
    else if (keyword == "end_header")
    {
      return elements;
    }
    else
    {
      fail("'" + keyword.substr(0, 40) + "' is not a PLY header keyword");
    }
  }
  throw InputError(path + ": the PLY header has no end_header line");
}

/** Hands out the body's values one at a time, as text (one element per line) or binary. */
class PLYBody
{
public:
  PLYBody(std::istream & file, const std::string & path, PLYFormat format, std::size_t headerLines)
    : m_File(file), m_Path(path), m_Format(format), m_Line(headerLines)
  {
  }

  /** Begins element `index` (1-based) of `name`: in ASCII, its line. */
  void
  BeginElement(const std::string & name, std::uint64_t index)
  {
    m_Element = name + " " + std::to_string(index);
    if (m_Format != PLYFormat::ASCII)
    {
      return;
    }
    std::string line;
    do
    {
      if (!std::getline(m_File, line))
      {
        throw InputError(m_Path + ": the file ends before " + m_Element + " (truncated?)");
      }
      ++m_Line;
    } while (line.find_first_not_of(" \t\r") == std::string::npos);
    m_Words.clear();
    m_Next = 0;
    std::istringstream stream(line);
    for (std::string w; stream >> w;)
    {
      m_Words.push_back(w);
    }
  }

  /** Ends the element: in ASCII, its line must hold nothing more. */
  void
  EndElement()
  {
    if (m_Format == PLYFormat::ASCII && m_Next != m_Words.size())
    {
      Fail("holds " + std::to_string(m_Words.size()) + " values, more than its properties declare");
    }
  }

  double
  Value(const std::string & type)
  {
    double value = 0.0;
    if (m_Format == PLYFormat::ASCII)
    {
      if (m_Next == m_Words.size())
      {
        Fail("holds " + std::to_string(m_Words.size()) + " values, fewer than its properties declare");
      }
      const std::string & word = m_Words[m_Next++];
      char * end = nullptr;
      value = std::strtod(word.c_str(), &end);
      if (word.empty() || *end != '\0')
      {
        Fail("'" + word.substr(0, 40) + "' is not a number");
      }
    }
    else
    {
      unsigned char bytes[8];
      const int size = PLYTypeSizes().at(type);
      if (!m_File.read(reinterpret_cast<char *>(bytes), size))
      {
        throw InputError(m_Path + ": the file ends inside " + m_Element + " (truncated?)");
      }
      value = DecodeBinary(bytes, type, m_Format == PLYFormat::BinaryBigEndian);
    }
    if (IsIntegerType(type) && value != std::floor(value))
    {
      Fail("'" + std::to_string(value) + "' is not an integer (property type " + type + ")");
    }
    return value;
  }

  [[noreturn]] void
  Fail(const std::string & message) const
  {
    throw InputError(m_Path + (m_Format == PLYFormat::ASCII ? " line " + std::to_string(m_Line) : std::string()) +
                     ": " + m_Element + " " + message);
  }

private:
  std::istream & m_File;
  std::string m_Path;
  PLYFormat m_Format;
  std::size_t m_Line;
  std::string m_Element;
  std::vector<std::string> m_Words;
  std::size_t m_Next{ 0 };
};

} // namespace

TriangleSurface
ReadPLY(const std::string & path)
{
  const std::string problem = InputFileProblem(path);
  if (!problem.empty())
  {
    throw InputError(path + ": " + problem);
  }
  std::ifstream file(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  // The header's lines may end in LF, CR LF or CR alone (files from other systems); the body begins after the line
  // end of end_header, and an ASCII body's lines may end in any of them too.
  std::size_t bodyStart = bytes.find("end_header");
  if (bodyStart != std::string::npos)
  {
    bodyStart += 10;
    bodyStart += bytes.compare(bodyStart, 2, "\r\n") == 0 ? 2 : bodyStart < bytes.size() ? 1 : 0;
  }
  else
  {
    bodyStart = bytes.size();
  }
  std::istringstream header(NormalizeTableText(bytes.substr(0, bodyStart)));
  PLYFormat format = PLYFormat::ASCII;
  std::size_t lines = 0;
  const std::vector<PLYElement> elements = ReadPLYHeader(header, path, format, lines);
  const auto vertexElement =
    std::find_if(elements.begin(), elements.end(), [](const PLYElement & e) { return e.Name == "vertex"; });
  if (vertexElement == elements.end())
  {
    throw InputError(path + ": the PLY header declares no 'vertex' element");
  }
  std::array<int, 3> coordinate{ -1, -1, -1 };
  for (std::size_t p = 0; p < vertexElement->Properties.size(); ++p)
  {
    const PLYProperty & property = vertexElement->Properties[p];
    for (int axis = 0; axis < 3; ++axis)
    {
      if (property.Name == std::string(1, char('x' + axis)) && property.CountType.empty())
      {
        coordinate[std::size_t(axis)] = int(p);
      }
    }
  }
  if (*std::min_element(coordinate.begin(), coordinate.end()) < 0)
  {
    throw InputError(path + ": the PLY 'vertex' element lacks one of the properties x, y, z");
  }
  if (vertexElement->Count > std::uint64_t(INT32_MAX))
  {
    throw InputError(path + ": more vertices than a surface can index (" + std::to_string(vertexElement->Count) + ")");
  }

  const double bodyBytes = double(bytes.size() - bodyStart);
  // Every element takes at least a byte per property in binary (its count, for a list) and two characters per
  // property in ASCII (a digit and a separator): counts beyond that are refused before anything is allocated.
  double minimumBytes = 0.0;
  for (const PLYElement & element : elements)
  {
    double perElement = 0.0;
    for (const PLYProperty & property : element.Properties)
    {
      perElement += format == PLYFormat::ASCII
                      ? 2.0
                      : double(PLYTypeSizes().at(property.CountType.empty() ? property.Type : property.CountType));
    }
    minimumBytes += perElement * double(element.Count);
  }
  if (minimumBytes > bodyBytes + 1.0)
  {
    throw InputError(path + ": the PLY header declares at least " + std::to_string(std::uint64_t(minimumBytes)) +
                     " bytes of data but the file holds " + std::to_string(std::uint64_t(std::max(bodyBytes, 0.0))) +
                     " (truncated?)");
  }

  TriangleSurface surface;
  std::vector<std::array<int, 3>> triangles;
  std::istringstream bodyText(format == PLYFormat::ASCII ? NormalizeTableText(bytes.substr(bodyStart))
                                                         : bytes.substr(bodyStart));
  PLYBody body(bodyText, path, format, lines);
  for (const PLYElement & element : elements)
  {
    const bool isVertex = element.Name == "vertex";
    const bool isFace = element.Name == "face";
    int cornerList = -1;
    if (isFace)
    {
      for (std::size_t p = 0; p < element.Properties.size(); ++p)
      {
        const PLYProperty & property = element.Properties[p];
        if (!property.CountType.empty() && (property.Name == "vertex_indices" || property.Name == "vertex_index") &&
            IsIntegerType(property.Type))
        {
          cornerList = int(p);
        }
      }
      if (cornerList < 0)
      {
        throw InputError(path + ": the PLY 'face' element has no integer list property vertex_indices");
      }
      triangles.reserve(std::size_t(std::min<std::uint64_t>(element.Count, 1u << 24)));
    }
    if (isVertex)
    {
      surface.Vertices.resize(Eigen::Index(element.Count), 3);
    }
    for (std::uint64_t i = 0; i < element.Count; ++i)
    {
      body.BeginElement(element.Name, i + 1);
      std::array<int, 3> triangle{};
      for (std::size_t p = 0; p < element.Properties.size(); ++p)
      {
        const PLYProperty & property = element.Properties[p];
        if (property.CountType.empty())
        {
          const double value = body.Value(property.Type);
          for (int axis = 0; axis < 3 && isVertex; ++axis)
          {
            if (int(p) == coordinate[std::size_t(axis)])
            {
              if (!std::isfinite(value))
              {
                body.Fail("has a coordinate that is not a finite number");
              }
              surface.Vertices(Eigen::Index(i), axis) = value;
            }
          }
          continue;
        }
        const double entries = body.Value(property.CountType);
        if (entries < 0.0 || entries > 1e6)
        {
          body.Fail("lists " + NumberText(entries) + " entries in '" + property.Name + "'");
        }
        if (int(p) == cornerList && entries != 3.0)
        {
          body.Fail("has " + NumberText(entries) + " corners; only triangles are read (triangulate it first)");
        }
        for (int k = 0; k < int(entries); ++k)
        {
          const double value = body.Value(property.Type);
          if (int(p) == cornerList)
          {
            if (value < 0.0 || value >= double(vertexElement->Count))
            {
              body.Fail("refers to vertex " + NumberText(value) + ", outside 0.." +
                        std::to_string(std::int64_t(vertexElement->Count) - 1) + " (PLY indices start at 0)");
            }
            triangle[std::size_t(k)] = int(value);
          }
        }
      }
      body.EndElement();
      if (isFace)
      {
        triangles.push_back(triangle);
      }
    }
  }
  if (triangles.empty())
  {
    throw InputError(path + ": no triangles (" + std::to_string(surface.Vertices.rows()) + " points)");
  }
  surface.Triangles.resize(Eigen::Index(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
  {
    for (int c = 0; c < 3; ++c)
    {
      surface.Triangles(Eigen::Index(t), c) = triangles[t][std::size_t(c)];
    }
  }
  return surface;
}

} // namespace foldfree::detail
