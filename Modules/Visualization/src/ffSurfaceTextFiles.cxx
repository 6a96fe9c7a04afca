#include "ffSurfaceTextFiles.h"
#include "ffCSVFields.h"
#include "ffInputError.h"

#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

namespace foldfree::detail
{

namespace
{

/** The lines of an OFF file with their comments removed, handed out one non-empty line at a time. */
class OFFLines
{
public:
  // Read whole, with a byte order mark dropped and CR LF or lone CR line ends made LF (files from other systems).
  OFFLines(const std::string & path) : m_Path(path)
  {
    std::string text;
    const std::string problem = ReadTableFile(path, text);
    if (!problem.empty())
    {
      throw InputError(path + ": " + problem);
    }
    m_Stream.str(text);
  }

  /** The tokens of the next line that has any; false at the end of the file. */
  bool
  Next(std::vector<std::string_view> & tokens)
  {
    tokens.clear();
    while (std::getline(m_Stream, m_Line))
    {
      ++m_LineNumber;
      const std::size_t comment = m_Line.find('#');
      if (comment != std::string::npos)
      {
        m_Line.erase(comment);
      }
      std::string_view rest(m_Line);
      while (!rest.empty())
      {
        const std::size_t begin = rest.find_first_not_of(" \t\r\f\v");
        if (begin == std::string_view::npos)
        {
          break;
        }
        rest.remove_prefix(begin);
        const std::size_t end = std::min(rest.find_first_of(" \t\r\f\v"), rest.size());
        tokens.push_back(rest.substr(0, end));
        rest.remove_prefix(end);
      }
      if (!tokens.empty())
      {
        return true;
      }
    }
    if (m_Stream.bad())
    {
      throw InputError(m_Path + ": read error after line " + std::to_string(m_LineNumber));
    }
    return false;
  }

  /** "<path>: line N: " */
  std::string
  Where() const
  {
    return m_Path + ": line " + std::to_string(m_LineNumber) + ": ";
  }

private:
  std::string m_Path;
  std::istringstream m_Stream;
  std::string m_Line;
  long m_LineNumber{ 0 };
};

/** from_chars, which is locale-independent, plus the leading '+' it does not accept. */
template <typename T>
bool
ParseNumber(std::string_view token, T & value)
{
  if (token.size() > 1 && token.front() == '+')
  {
    token.remove_prefix(1);
  }
  const char * end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

double
ParseReal(std::string_view token, const OFFLines & lines)
{
  double value = 0.0;
  if (!ParseNumber(token, value))
  {
    throw InputError(lines.Where() + "'" + std::string(token) + "' is not a number");
  }
  return value;
}

long long
ParseInteger(std::string_view token, const OFFLines & lines, const char * what)
{
  long long value = 0;
  if (!ParseNumber(token, value))
  {
    throw InputError(lines.Where() + "'" + std::string(token) + "' is not an integer (" + what + ")");
  }
  return value;
}

/** Whether `keyword` is OFF with the optional prefixes [ST][C][N] of the format; throws for the dimensions it names
 * that this reader does not handle. Returns false for something that is not an OFF keyword at all. */
bool
IsOFFKeyword(std::string_view keyword, const OFFLines & lines)
{
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF")
  {
    return false;
  }
  std::string_view prefix = keyword.substr(0, keyword.size() - 3);
  for (std::string_view part : { std::string_view("ST"), std::string_view("C"), std::string_view("N") })
  {
    if (prefix.substr(0, part.size()) == part)
    {
      prefix.remove_prefix(part.size());
    }
  }
  if (!prefix.empty() && (prefix.back() == '4' || prefix.back() == 'n'))
  {
    throw InputError(lines.Where() + "'" + std::string(keyword) +
                     "' (points in 4 or n dimensions) is not supported; only 3-D OFF surfaces are");
  }
  return prefix.empty();
}

} // namespace

TriangleSurface
ReadOFF(const std::string & path)
{
  OFFLines lines(path);
  std::vector<std::string_view> tokens;
  if (!lines.Next(tokens))
  {
    throw InputError(path + ": the file is empty (an OFF file begins with 'OFF')");
  }
  if (!IsOFFKeyword(tokens[0], lines))
  {
    throw InputError(lines.Where() + "the file does not begin with 'OFF' but with '" + std::string(tokens[0]) + "'");
  }
  const bool plain = tokens[0] == "OFF";
  const std::string keyword(tokens[0]);
  tokens.erase(tokens.begin());
  if (!tokens.empty() && tokens[0] == "BINARY")
  {
    throw InputError(lines.Where() + "binary OFF is not supported; write the file as text");
  }
  // The counts may share the header's line.
  if (tokens.empty() && !lines.Next(tokens))
  {
    throw InputError(path + ": the file ends after the header, before the vertex and face counts");
  }
  if (tokens.size() < 2 || tokens.size() > 3)
  {
    throw InputError(lines.Where() + "expected the counts '#vertices #faces [#edges]', found " +
                     std::to_string(tokens.size()) + " values");
  }
  const long long vertexCount = ParseInteger(tokens[0], lines, "vertex count");
  const long long faceCount = ParseInteger(tokens[1], lines, "face count");
  if (tokens.size() == 3)
  {
    ParseInteger(tokens[2], lines, "edge count");
  }
  if (vertexCount < 0 || faceCount < 0 || vertexCount > INT_MAX || faceCount > INT_MAX)
  {
    throw InputError(lines.Where() + "vertex and face counts must lie in 0.." + std::to_string(INT_MAX));
  }
  if (faceCount == 0)
  {
    throw InputError(lines.Where() + "the file has no faces, so no triangles");
  }
  // Nothing is allocated for counts the file cannot hold: every vertex and face takes more than a byte.
  std::error_code sizeError;
  const auto bytes = std::filesystem::file_size(path, sizeError);
  if (!sizeError && double(vertexCount) + double(faceCount) > double(bytes))
  {
    throw InputError(lines.Where() + "the counts declare " + std::to_string(vertexCount) + " vertices and " +
                     std::to_string(faceCount) + " faces, more than the file's " + std::to_string(bytes) +
                     " bytes can hold (truncated?)");
  }

  TriangleSurface surface;
  surface.Vertices.resize(static_cast<Eigen::Index>(vertexCount), 3);
  for (long long v = 0; v < vertexCount; ++v)
  {
    if (!lines.Next(tokens))
    {
      throw InputError(path + ": the file ends after " + std::to_string(v) + " of " + std::to_string(vertexCount) +
                       " vertices");
    }
    // COFF, NOFF, ... append colours, normals or texture coordinates; plain OFF has exactly x y z.
    if (tokens.size() < 3 || (plain && tokens.size() != 3))
    {
      throw InputError(lines.Where() + "vertex " + std::to_string(v) + ": expected 'x y z'" +
                       (plain ? "" : " followed by the values " + keyword + " adds") + ", found " +
                       std::to_string(tokens.size()) + " values");
    }
    for (std::size_t t = 0; t < tokens.size(); ++t)
    {
      const double value = ParseReal(tokens[t], lines);
      if (t < 3)
      {
        if (!std::isfinite(value))
        {
          throw InputError(lines.Where() + "vertex " + std::to_string(v) + " has a non-finite coordinate '" +
                           std::string(tokens[t]) + "'");
        }
        surface.Vertices(static_cast<Eigen::Index>(v), static_cast<Eigen::Index>(t)) = value;
      }
    }
  }
  surface.Triangles.resize(static_cast<Eigen::Index>(faceCount), 3);
  for (long long f = 0; f < faceCount; ++f)
  {
    if (!lines.Next(tokens))
    {
      throw InputError(path + ": the file ends after " + std::to_string(f) + " of " + std::to_string(faceCount) +
                       " faces");
    }
    const long long corners = ParseInteger(tokens[0], lines, "corner count");
    if (corners != 3)
    {
      throw InputError(lines.Where() + "face " + std::to_string(f) + " has " + std::to_string(corners) +
                       " corners; only triangles are supported (triangulate the surface first)");
    }
    if (tokens.size() < 4)
    {
      throw InputError(lines.Where() + "face " + std::to_string(f) + " lists " + std::to_string(tokens.size() - 1) +
                       " of its 3 corner indices");
    }
    for (int c = 0; c < 3; ++c)
    {
      const long long index = ParseInteger(tokens[static_cast<std::size_t>(c) + 1], lines, "corner index");
      if (index < 0 || index >= vertexCount)
      {
        throw InputError(lines.Where() + "face " + std::to_string(f) + " corner " + std::to_string(c) + " is vertex " +
                         std::to_string(index) + ", outside 0.." + std::to_string(vertexCount - 1) + " (the file has " +
                         std::to_string(vertexCount) + " vertices)");
      }
      surface.Triangles(static_cast<Eigen::Index>(f), c) = static_cast<int>(index);
    }
    // A colour may follow: an index into a colour map or 3-4 components.
    for (std::size_t t = 4; t < tokens.size(); ++t)
    {
      ParseReal(tokens[t], lines);
    }
  }
  return surface;
}

namespace
{

void
WriteCoordinates(std::ostream & stream, const char * prefix, const TriangleSurface & surface)
{
  std::array<char, 64> buffer{};
  for (Eigen::Index v = 0; v < surface.Vertices.rows(); ++v)
  {
    stream << prefix;
    for (int d = 0; d < 3; ++d)
    {
      // Shortest round-trip form: exact, and locale-independent unlike operator<<.
      const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), surface.Vertices(v, d));
      stream.write(buffer.data(), result.ptr - buffer.data());
      stream << (d < 2 ? ' ' : '\n');
    }
  }
}

} // namespace

void
WriteOFF(std::ostream & stream, const TriangleSurface & surface)
{
  stream << "OFF\n" << surface.Vertices.rows() << ' ' << surface.Triangles.rows() << " 0\n";
  WriteCoordinates(stream, "", surface);
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    stream << "3 " << surface.Triangles(t, 0) << ' ' << surface.Triangles(t, 1) << ' ' << surface.Triangles(t, 2)
           << '\n';
  }
}

void
WriteOBJ(std::ostream & stream, const TriangleSurface & surface)
{
  stream << "# " << surface.Vertices.rows() << " vertices, " << surface.Triangles.rows() << " triangles\n";
  WriteCoordinates(stream, "v ", surface);
  for (Eigen::Index t = 0; t < surface.Triangles.rows(); ++t)
  {
    stream << "f " << surface.Triangles(t, 0) + 1 << ' ' << surface.Triangles(t, 1) + 1 << ' '
           << surface.Triangles(t, 2) + 1 << '\n';
  }
}

} // namespace foldfree::detail
