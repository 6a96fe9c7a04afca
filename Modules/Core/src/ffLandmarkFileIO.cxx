#include "ffLandmarkFileIO.h"
#include "ffFileExtension.h"
#include "ffAtomicOutputFile.h"
#include "ffCSVFields.h"
#include "ffInputError.h"
#include "ffLandmarkPairTable.h"

#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <system_error>

namespace foldfree
{
namespace
{
enum class FileFormat
{
  SlicerFcsv,
  SlicerJson,
  Csv,
  ElastixPts
};

constexpr const char * SupportedExtensions = ".fcsv (Slicer), .mrk.json (Slicer), .csv, .txt, .pts (elastix)";
constexpr const char * SlicerFcsvColumns = "id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID";
constexpr const char * MarkupsSchema =
  "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
  "markups-schema-v1.0.3.json#";
constexpr const char * AxisNames[] = { "x", "y", "z" };

[[noreturn]] void
Fail(const std::string & path, const std::string & what)
{
  throw InputError(path + ": " + what);
}

[[noreturn]] void
FailAt(const std::string & path, std::size_t line, const std::string & what)
{
  Fail(path, "line " + std::to_string(line) + ": " + what);
}

std::string
Trim(const std::string & text)
{
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos)
  {
    return {};
  }
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

// Errors from Core and from AtomicOutputFile name the path inside the message; callers of this file rely on
// every message beginning with it.
[[noreturn]] void
RethrowNamingPath(const std::string & path, const InputError & error)
{
  const std::string message = error.what();
  if (message.compare(0, path.size(), path) == 0)
  {
    throw error;
  }
  // ReadLandmarkPairTable's "landmark file 'P' line 3: ..." becomes "P: line 3: ...".
  const std::string pairTablePrefix = "landmark file '" + path + "'";
  if (message.compare(0, pairTablePrefix.size(), pairTablePrefix) == 0)
  {
    const std::string rest = Trim(message.substr(pairTablePrefix.size()));
    throw InputError(path + ": " + (rest.compare(0, 1, ":") == 0 ? Trim(rest.substr(1)) : rest));
  }
  Fail(path, message);
}

FileFormat
FormatOf(const std::string & path)
{
  if (HasExtension(path, ".mrk.json"))
  {
    return FileFormat::SlicerJson;
  }
  if (HasExtension(path, ".fcsv"))
  {
    return FileFormat::SlicerFcsv;
  }
  if (HasExtension(path, ".csv") || HasExtension(path, ".txt"))
  {
    return FileFormat::Csv;
  }
  if (HasExtension(path, ".pts"))
  {
    return FileFormat::ElastixPts;
  }
  Fail(path, "unknown landmark file extension; supported: " + std::string(SupportedExtensions));
}

std::string
ReadWholeFile(const std::string & path)
{
  std::string text;
  const std::string unreadable = ReadTableFile(path, text); // the byte order mark and CR line ends dealt with
  if (!unreadable.empty())
  {
    Fail(path, unreadable == "no such file" ? "the landmark file does not exist" : unreadable);
  }
  return text;
}

/** Lines without their end-of-line characters; line i + 1 in messages. */
std::vector<std::string>
SplitLines(const std::string & text)
{
  std::vector<std::string> lines;
  std::istringstream stream(text);
  std::string line;
  while (std::getline(stream, line))
  {
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    lines.push_back(line);
  }
  return lines;
}

/** Comma-separated fields; Slicer quotes labels and descriptions that hold commas, a doubled quote inside
 * quotes standing for one. Unquoted fields are trimmed, quoted ones kept as they are. */
std::vector<std::string>
SplitCsvFields(const std::string & path, std::size_t lineNumber, const std::string & line)
{
  std::vector<std::string> fields;
  std::string field;
  bool inQuotes = false;
  bool wasQuoted = false;
  const auto finishField = [&]()
  {
    fields.push_back(wasQuoted ? field : Trim(field));
    field.clear();
    wasQuoted = false;
  };
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (inQuotes)
    {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
      {
        field += '"';
        ++i;
      }
      else if (c == '"')
      {
        inQuotes = false;
      }
      else
      {
        field += c;
      }
    }
    else if (c == ',')
    {
      finishField();
    }
    else if (c == '"' && !wasQuoted && Trim(field).empty())
    {
      field.clear();
      inQuotes = wasQuoted = true;
    }
    else if (wasQuoted)
    {
      if (c != ' ' && c != '\t' && c != '\r')
      {
        FailAt(path, lineNumber, "text after the closing quote of field " + std::to_string(fields.size() + 1));
      }
    }
    else
    {
      field += c;
    }
  }
  if (inQuotes)
  {
    FailAt(path, lineNumber, "field " + std::to_string(fields.size() + 1) + " opens a quote that is not closed");
  }
  finishField();
  return fields;
}

/** `where` names the field, e.g. "column 3 (y)". */
double
ParseNumber(const std::string & path, std::size_t lineNumber, const std::string & where, const std::string & text)
{
  const std::string trimmed = Trim(text);
  const char * begin = trimmed.data();
  const char * end = begin + trimmed.size();
  // from_chars (locale-independent, unlike strtod) refuses the leading '+' that printf("%+g") writes.
  if (trimmed.size() > 1 && trimmed[0] == '+' &&
      (std::isdigit(static_cast<unsigned char>(trimmed[1])) || trimmed[1] == '.'))
  {
    ++begin;
  }
  double value = 0.0;
  const auto [last, error] = std::from_chars(begin, end, value);
  if (trimmed.empty() || error == std::errc::invalid_argument || last != end)
  {
    FailAt(path, lineNumber, where + ": '" + trimmed + "' is not a number");
  }
  if (error == std::errc::result_out_of_range || !std::isfinite(value))
  {
    FailAt(path, lineNumber, where + ": '" + trimmed + "' is not a finite number (NaN, Inf or out of range)");
  }
  return value;
}

/** True, with `value` set, when `line` is the header line `# key = value` (key case-insensitive). */
bool
HeaderValue(const std::string & line, const std::string & key, std::string & value)
{
  const auto equals = line.find('=');
  if (line.empty() || line[0] != '#' || equals == std::string::npos)
  {
    return false;
  }
  if (LowerCase(Trim(line.substr(1, equals - 1))) != LowerCase(key))
  {
    return false;
  }
  value = Trim(line.substr(equals + 1));
  return true;
}

/** Slicer's names and its older numeric codes (vtkMRMLStorageNode: 0 RAS, 1 LPS, 2 IJK). */
CoordinateSystem
ParseCoordinateSystem(const std::string & what, const std::string & value)
{
  const std::string name = LowerCase(Trim(value));
  if (name == "0" || name == "ras")
  {
    return CoordinateSystem::RAS;
  }
  if (name == "1" || name == "lps")
  {
    return CoordinateSystem::LPS;
  }
  if (name == "2" || name == "ijk")
  {
    throw InputError(what + ": coordinate system IJK (voxel indices) is not supported; save the markups in RAS or "
                            "LPS");
  }
  throw InputError(what + ": unknown coordinate system '" + value + "' (expected RAS, LPS, 0 or 1)");
}

/** RAS and LPS differ by the sign of x and y, so the same flip converts either way. */
Eigen::MatrixXd
FlipRASLPS(Eigen::MatrixXd points)
{
  points.leftCols(2) *= -1.0;
  return points;
}

/** #L by 3 from rows of 2 or 3 values (z = 0 for 2). */
Eigen::MatrixXd
ToMatrix(const std::vector<Eigen::Vector3d> & points)
{
  Eigen::MatrixXd matrix(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t r = 0; r < points.size(); ++r)
  {
    matrix.row(static_cast<Eigen::Index>(r)) = points[r].transpose();
  }
  return matrix;
}

Eigen::MatrixXd
PadTo3D(const Eigen::MatrixXd & points)
{
  Eigen::MatrixXd padded = Eigen::MatrixXd::Zero(points.rows(), 3);
  padded.leftCols(std::min<Eigen::Index>(points.cols(), 3)) = points.leftCols(std::min<Eigen::Index>(points.cols(), 3));
  return padded;
}

/** Column positions of x, y, z (-1 if absent) and label (-1 if absent), by case-insensitive name. */
struct ColumnLayout
{
  int Axis[3]{ -1, -1, -1 };
  int Label{ -1 };
  int Time{ -1 }; // ANTs' t column
};

ColumnLayout
FindColumns(const std::vector<std::string> & names)
{
  ColumnLayout layout;
  for (std::size_t c = 0; c < names.size(); ++c)
  {
    const std::string name = LowerCase(names[c]);
    for (int d = 0; d < 3; ++d)
    {
      if (name == AxisNames[d] && layout.Axis[d] < 0)
      {
        layout.Axis[d] = static_cast<int>(c);
      }
    }
    if (name == "label" && layout.Label < 0)
    {
      layout.Label = static_cast<int>(c);
    }
    if (name == "t" && layout.Time < 0)
    {
      layout.Time = static_cast<int>(c);
    }
  }
  return layout;
}

std::string
ColumnName(const std::vector<std::string> & names, int column)
{
  return "column " + std::to_string(column + 1) + " (" + names[static_cast<std::size_t>(column)] + ")";
}

LandmarkSet
ReadSlicerFcsv(const std::string & path, const std::string & text)
{
  CoordinateSystem system = CoordinateSystem::RAS; // Slicer's world; files before Slicer 4.11 do not say so
  std::vector<std::string> columns = SplitCsvFields(path, 0, SlicerFcsvColumns);
  ColumnLayout layout = FindColumns(columns);
  std::vector<Eigen::Vector3d> points;
  LandmarkSet set;
  const std::vector<std::string> lines = SplitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i)
  {
    const std::size_t lineNumber = i + 1;
    const std::string line = Trim(lines[i]);
    std::string value;
    if (HeaderValue(line, "CoordinateSystem", value))
    {
      system = ParseCoordinateSystem(path + ": line " + std::to_string(lineNumber), value);
      continue;
    }
    if (HeaderValue(line, "columns", value))
    {
      columns = SplitCsvFields(path, lineNumber, value);
      layout = FindColumns(columns);
      for (int d = 0; d < 3; ++d)
      {
        if (layout.Axis[d] < 0)
        {
          FailAt(path, lineNumber, "the columns header has no '" + std::string(AxisNames[d]) + "' column");
        }
      }
      continue;
    }
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    const std::vector<std::string> fields = SplitCsvFields(path, lineNumber, line);
    const int needed = 1 + *std::max_element(std::begin(layout.Axis), std::end(layout.Axis));
    if (static_cast<int>(fields.size()) < needed)
    {
      FailAt(path,
             lineNumber,
             std::to_string(fields.size()) + " fields, but the columns put x, y, z within the first " +
               std::to_string(needed));
    }
    Eigen::Vector3d point;
    for (int d = 0; d < 3; ++d)
    {
      point[d] = ParseNumber(path, lineNumber, ColumnName(columns, layout.Axis[d]), fields[layout.Axis[d]]);
    }
    points.push_back(point);
    set.Labels.push_back(layout.Label >= 0 && layout.Label < static_cast<int>(fields.size()) ? fields[layout.Label]
                                                                                             : std::string());
  }
  if (points.empty())
  {
    Fail(path, "holds no landmark points");
  }
  set.Points = ToMatrix(points);
  if (system == CoordinateSystem::RAS)
  {
    set.Points = FlipRASLPS(set.Points);
  }
  return set;
}

std::string
JsonTypeName(const nlohmann::json & value)
{
  return value.type_name();
}

LandmarkSet
ReadSlicerMarkupsJson(const std::string & path, const std::string & text)
{
  nlohmann::json root;
  try
  {
    root = nlohmann::json::parse(text);
  }
  catch (const nlohmann::json::exception & error)
  {
    // nlohmann's message names the line and column.
    Fail(path, std::string("not valid JSON: ") + error.what());
  }
  if (!root.is_object() || !root.contains("markups") || !root["markups"].is_array())
  {
    Fail(path, "no 'markups' array: not a Slicer markups JSON file");
  }
  if (root["markups"].empty())
  {
    Fail(path, "'markups' is empty: the file holds no landmark points");
  }
  const nlohmann::json & markup = root["markups"][0];
  if (!markup.is_object())
  {
    Fail(path, "markups[0] is a " + JsonTypeName(markup) + ", not an object");
  }
  CoordinateSystem system = CoordinateSystem::RAS; // the schema's default
  if (markup.contains("coordinateSystem"))
  {
    if (!markup["coordinateSystem"].is_string())
    {
      Fail(path, "markups[0].coordinateSystem is not a string");
    }
    system =
      ParseCoordinateSystem(path + ": markups[0].coordinateSystem", markup["coordinateSystem"].get<std::string>());
  }
  if (markup.contains("coordinateUnits"))
  {
    const nlohmann::json & units = markup["coordinateUnits"];
    const bool millimetres =
      units.is_string()
        ? units.get<std::string>() == "mm"
        : units.is_array() &&
            std::all_of(units.begin(), units.end(), [](const nlohmann::json & unit) { return unit == "mm"; });
    if (!millimetres)
    {
      Fail(path, "markups[0].coordinateUnits is " + units.dump() + "; only mm is supported");
    }
  }
  if (!markup.contains("controlPoints") || !markup["controlPoints"].is_array() || markup["controlPoints"].empty())
  {
    Fail(path, "markups[0] has no controlPoints: the file holds no landmark points");
  }
  const nlohmann::json & controlPoints = markup["controlPoints"];
  LandmarkSet set;
  set.Points.resize(static_cast<Eigen::Index>(controlPoints.size()), 3);
  for (std::size_t i = 0; i < controlPoints.size(); ++i)
  {
    const std::string where = "markups[0].controlPoints[" + std::to_string(i) + "]";
    const nlohmann::json & point = controlPoints[i];
    if (!point.is_object())
    {
      Fail(path, where + " is a " + JsonTypeName(point) + ", not an object");
    }
    if (point.contains("positionStatus") && point["positionStatus"] != "defined")
    {
      Fail(path,
           where + " has positionStatus " + point["positionStatus"].dump() +
             "; every landmark must be placed (defined), since skipping one would shift the pairing");
    }
    if (!point.contains("position") || !point["position"].is_array() || point["position"].size() != 3)
    {
      Fail(path, where + ".position is not an array of 3 numbers");
    }
    for (std::size_t d = 0; d < 3; ++d)
    {
      const nlohmann::json & coordinate = point["position"][d];
      if (!coordinate.is_number() || !std::isfinite(coordinate.get<double>()))
      {
        Fail(path, where + ".position[" + std::to_string(d) + "] is " + coordinate.dump() + ", not a finite number");
      }
      set.Points(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d)) = coordinate.get<double>();
    }
    std::string label;
    if (point.contains("label") && !point["label"].is_null())
    {
      if (!point["label"].is_string())
      {
        Fail(path, where + ".label is not a string");
      }
      label = point["label"].get<std::string>();
    }
    set.Labels.push_back(label);
  }
  if (system == CoordinateSystem::RAS)
  {
    set.Points = FlipRASLPS(set.Points);
  }
  return set;
}

LandmarkSet
ReadPointCsv(const std::string & path, const std::string & text)
{
  const std::vector<std::string> lines = SplitLines(text);
  std::size_t i = 0;
  while (i < lines.size() && (Trim(lines[i]).empty() || Trim(lines[i])[0] == '#'))
  {
    ++i;
  }
  if (i == lines.size())
  {
    Fail(path, "no header row (expected x,y,z and optionally label) and no landmark points");
  }
  const std::size_t headerLine = i + 1;
  const std::vector<std::string> header = SplitCsvFields(path, headerLine, Trim(lines[i]));
  const ColumnLayout layout = FindColumns(header);
  std::set<std::string> seen;
  for (const std::string & name : header)
  {
    if (!name.empty() && !seen.insert(LowerCase(name)).second)
    {
      FailAt(path, headerLine, "column '" + name + "' appears twice in the header");
    }
  }
  if (layout.Axis[0] < 0 || layout.Axis[1] < 0)
  {
    const bool pairs = seen.count("fixed_x") > 0;
    FailAt(path,
           headerLine,
           pairs ? "this is a landmark pair table (fixed_x, ..., moving_x, ...), not a single point set: give it "
                   "as the pair table (warp --landmarks, tetwarp --landmarks)"
                 : "the header '" + Trim(lines[i]) + "' has no x and y columns (expected x,y,z and optionally label)");
  }
  std::vector<Eigen::Vector3d> points;
  std::vector<double> times;
  LandmarkSet set;
  for (++i; i < lines.size(); ++i)
  {
    const std::size_t lineNumber = i + 1;
    const std::string line = Trim(lines[i]);
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    const std::vector<std::string> fields = SplitCsvFields(path, lineNumber, line);
    if (fields.size() != header.size())
    {
      FailAt(path,
             lineNumber,
             std::to_string(fields.size()) + " fields, but the header has " + std::to_string(header.size()));
    }
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    for (int d = 0; d < 3; ++d)
    {
      if (layout.Axis[d] >= 0)
      {
        point[d] = ParseNumber(path, lineNumber, ColumnName(header, layout.Axis[d]), fields[layout.Axis[d]]);
      }
    }
    if (layout.Time >= 0)
    {
      times.push_back(ParseNumber(path, lineNumber, ColumnName(header, layout.Time), fields[layout.Time]));
    }
    points.push_back(point);
    set.Labels.push_back(layout.Label >= 0 ? fields[layout.Label] : std::string());
  }
  if (points.empty())
  {
    Fail(path, "the header is followed by no landmark points");
  }
  set.Points = ToMatrix(points);
  set.Times = Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(times.size()));
  return set;
}

void
ValidateGeometry(const std::string & path, const ImageGeometry & geometry)
{
  if (!geometry.Origin.allFinite() || !geometry.Spacing.allFinite() || !geometry.Direction.allFinite())
  {
    Fail(path, "the image geometry for voxel indices holds NaN or Inf");
  }
  if ((geometry.Spacing.array() <= 0.0).any())
  {
    Fail(path, "the image geometry for voxel indices has a spacing that is not positive");
  }
  if (std::abs(geometry.Direction.determinant()) < 1e-12)
  {
    Fail(path, "the image geometry for voxel indices has a direction matrix that is not invertible");
  }
}

/** ITK's continuous index to physical point, row by row: Origin + Direction * diag(Spacing) * index. */
Eigen::MatrixXd
IndexToPhysical(const Eigen::MatrixXd & index, const ImageGeometry & geometry)
{
  const Eigen::Matrix3d indexToPhysical = geometry.Direction * geometry.Spacing.asDiagonal();
  return (index * indexToPhysical.transpose()).rowwise() + geometry.Origin.transpose();
}

Eigen::MatrixXd
PhysicalToIndex(const Eigen::MatrixXd & points, const ImageGeometry & geometry)
{
  const Eigen::Matrix3d physicalToIndex = (geometry.Direction * geometry.Spacing.asDiagonal()).inverse();
  return (points.rowwise() - geometry.Origin.transpose()) * physicalToIndex.transpose();
}

std::vector<std::string>
SplitWhitespace(const std::string & line)
{
  std::vector<std::string> tokens;
  std::istringstream stream(line);
  std::string token;
  while (stream >> token)
  {
    tokens.push_back(token);
  }
  return tokens;
}

LandmarkSet
ReadElastixPts(const std::string & path, const std::string & text, const ImageGeometry * geometry)
{
  const std::vector<std::string> lines = SplitLines(text);
  std::vector<std::size_t> significant; // line indices that are not blank
  for (std::size_t i = 0; i < lines.size(); ++i)
  {
    if (!Trim(lines[i]).empty())
    {
      significant.push_back(i);
    }
  }
  if (significant.empty())
  {
    Fail(path, "is empty: no 'point'/'index' line and no landmark points");
  }
  const std::size_t kindLine = significant[0] + 1;
  const std::string kind = LowerCase(Trim(lines[significant[0]]));
  if (kind != "point" && kind != "index")
  {
    // elastix itself would assume 'index' here, which silently means voxel indices; make the file say it.
    FailAt(path, kindLine, "the first line must be 'point' or 'index', not '" + Trim(lines[significant[0]]) + "'");
  }
  const bool isIndex = kind == "index";
  if (isIndex && geometry == nullptr)
  {
    FailAt(path, kindLine, "the file holds voxel indices ('index'), which need the image geometry; none was given");
  }
  if (isIndex)
  {
    ValidateGeometry(path, *geometry);
  }
  if (significant.size() < 2)
  {
    Fail(path, "no point count after the '" + kind + "' line");
  }
  const std::size_t countLine = significant[1] + 1;
  const std::string countText = Trim(lines[significant[1]]);
  long long count = 0;
  const auto [last, error] = std::from_chars(countText.data(), countText.data() + countText.size(), count);
  if (error != std::errc() || last != countText.data() + countText.size() || count < 0)
  {
    FailAt(path, countLine, "the point count '" + countText + "' is not a non-negative whole number");
  }
  if (count == 0)
  {
    FailAt(path, countLine, "the point count is 0: the file holds no landmark points");
  }
  const std::size_t held = significant.size() - 2;
  if (held != static_cast<std::size_t>(count))
  {
    FailAt(path,
           countLine,
           "the file declares " + std::to_string(count) + " points but holds " + std::to_string(held) +
             (held == 1 ? " point line" : " point lines"));
  }
  std::vector<Eigen::Vector3d> points;
  std::size_t dimension = 0;
  for (std::size_t k = 2; k < significant.size(); ++k)
  {
    const std::size_t lineNumber = significant[k] + 1;
    const std::vector<std::string> tokens = SplitWhitespace(lines[significant[k]]);
    if (tokens.size() != 2 && tokens.size() != 3)
    {
      FailAt(path, lineNumber, std::to_string(tokens.size()) + " values; a point has 2 or 3");
    }
    if (dimension == 0)
    {
      dimension = tokens.size();
    }
    if (tokens.size() != dimension)
    {
      FailAt(path,
             lineNumber,
             std::to_string(tokens.size()) + " values, but the first point has " + std::to_string(dimension));
    }
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    for (std::size_t d = 0; d < tokens.size(); ++d)
    {
      point[static_cast<Eigen::Index>(d)] =
        ParseNumber(path, lineNumber, "value " + std::to_string(d + 1) + " (" + AxisNames[d] + ")", tokens[d]);
    }
    points.push_back(point);
  }
  LandmarkSet set;
  set.Points = ToMatrix(points);
  if (isIndex)
  {
    set.Points = IndexToPhysical(set.Points, *geometry);
  }
  set.Labels.assign(points.size(), std::string());
  return set;
}

/** True when `text` is transformix's outputpoints.txt: its first non-blank line begins with "Point" and holds the
 * "InputPoint = [" field (a CSV header never does). */
bool
IsTransformixOutput(const std::string & text)
{
  for (const std::string & line : SplitLines(text))
  {
    const std::string trimmed = Trim(line);
    if (!trimmed.empty())
    {
      return trimmed.compare(0, 5, "Point") == 0 && trimmed.find("InputPoint") != std::string::npos &&
             trimmed.find('=') != std::string::npos;
    }
  }
  return false;
}

/** transformix's outputpoints.txt (elastix TransformBase::TransformPointsSomePoints): one line per point,
 * "Point\t<j>\t; InputIndex = [ i j k ]\t; InputPoint = [ x y z ]\t; OutputIndexFixed = [ ... ]\t; OutputPoint = [ ...
 * ] \t; Deformation = [ ... ]" and optionally "\t; OutputIndexMoving = [ ... ]". Points are LPS mm. */
LandmarkSet
ReadTransformixOutput(const std::string & path, const std::string & text, TransformixPoint which)
{
  const std::string wanted = which == TransformixPoint::Input ? "InputPoint" : "OutputPoint";
  const std::vector<std::string> lines = SplitLines(text);
  std::vector<Eigen::Vector3d> points;
  std::size_t dimension = 0;
  for (std::size_t i = 0; i < lines.size(); ++i)
  {
    const std::size_t lineNumber = i + 1;
    const std::string line = Trim(lines[i]);
    if (line.empty())
    {
      continue;
    }
    std::vector<std::string> parts;
    std::size_t begin = 0;
    for (std::size_t end = line.find(';');; end = line.find(';', begin))
    {
      parts.push_back(Trim(line.substr(begin, end == std::string::npos ? std::string::npos : end - begin)));
      if (end == std::string::npos)
      {
        break;
      }
      begin = end + 1;
    }
    const std::vector<std::string> head = SplitWhitespace(parts[0]);
    if (head.size() != 2 || head[0] != "Point")
    {
      FailAt(path,
             lineNumber,
             "expected 'Point <number>' at the start of a transformix output line, not '" + parts[0].substr(0, 60) +
               "'");
    }
    if (head[1] != std::to_string(points.size()))
    {
      FailAt(path,
             lineNumber,
             "'Point " + head[1].substr(0, 20) + "' where point " + std::to_string(points.size()) +
               " was expected (transformix numbers its points from 0, one per line)");
    }
    bool found = false;
    for (std::size_t k = 1; k < parts.size() && !found; ++k)
    {
      const auto equals = parts[k].find('=');
      if (equals == std::string::npos || Trim(parts[k].substr(0, equals)) != wanted)
      {
        continue;
      }
      found = true;
      const std::string value = Trim(parts[k].substr(equals + 1));
      if (value.size() < 2 || value.front() != '[' || value.back() != ']')
      {
        FailAt(path, lineNumber, wanted + ": '" + value.substr(0, 60) + "' is not a bracketed list [ x y z ]");
      }
      const std::vector<std::string> tokens = SplitWhitespace(value.substr(1, value.size() - 2));
      if (tokens.size() != 2 && tokens.size() != 3)
      {
        FailAt(path, lineNumber, wanted + ": " + std::to_string(tokens.size()) + " values; a point has 2 or 3");
      }
      if (dimension == 0)
      {
        dimension = tokens.size();
      }
      if (tokens.size() != dimension)
      {
        FailAt(path,
               lineNumber,
               wanted + ": " + std::to_string(tokens.size()) + " values, but the first point has " +
                 std::to_string(dimension));
      }
      Eigen::Vector3d point = Eigen::Vector3d::Zero();
      for (std::size_t d = 0; d < tokens.size(); ++d)
      {
        point[static_cast<Eigen::Index>(d)] = ParseNumber(
          path, lineNumber, wanted + " value " + std::to_string(d + 1) + " (" + AxisNames[d] + ")", tokens[d]);
      }
      points.push_back(point);
    }
    if (!found)
    {
      FailAt(path, lineNumber, "no '" + wanted + " = [ ... ]' field on this transformix output line");
    }
  }
  if (points.empty())
  {
    Fail(path, "holds no landmark points");
  }
  LandmarkSet set;
  set.Points = ToMatrix(points);
  set.Labels.assign(points.size(), std::string());
  return set;
}

bool
IsCsvFormat(FileFormat format)
{
  return format == FileFormat::SlicerFcsv || format == FileFormat::Csv;
}

void
ValidateForWriting(const std::string & path,
                   const LandmarkSet & set,
                   FileFormat format,
                   CoordinateSystem system,
                   bool pointsAsIndex,
                   const ImageGeometry * geometry)
{
  if (set.Points.cols() != 3 || set.Points.rows() < 1)
  {
    Fail(path,
         "cannot write " + std::to_string(set.Points.rows()) + " by " + std::to_string(set.Points.cols()) +
           " points: a landmark set is #L by 3 with at least one point");
  }
  for (Eigen::Index r = 0; r < set.Points.rows(); ++r)
  {
    for (Eigen::Index d = 0; d < 3; ++d)
    {
      if (!std::isfinite(set.Points(r, d)))
      {
        Fail(path,
             "cannot write point " + std::to_string(r) + ": its " + AxisNames[d] +
               " coordinate is not finite (NaN/Inf)");
      }
    }
  }
  if (set.Times.size() != 0 && set.Times.size() != set.Points.rows())
  {
    Fail(path,
         "cannot write " + std::to_string(set.Points.rows()) + " points with " + std::to_string(set.Times.size()) +
           " t values");
  }
  if (set.Times.size() != 0 && format != FileFormat::Csv)
  {
    Fail(path, "only .csv and .txt files hold ANTs' t column");
  }
  for (Eigen::Index r = 0; r < set.Times.size(); ++r)
  {
    if (!std::isfinite(set.Times[r]))
    {
      Fail(path, "cannot write point " + std::to_string(r) + ": its t value is not finite (NaN/Inf)");
    }
  }
  if (!set.Labels.empty() && set.Labels.size() != static_cast<std::size_t>(set.Points.rows()))
  {
    Fail(path,
         "cannot write " + std::to_string(set.Points.rows()) + " points with " + std::to_string(set.Labels.size()) +
           " labels");
  }
  if (IsCsvFormat(format))
  {
    for (std::size_t i = 0; i < set.Labels.size(); ++i)
    {
      if (set.Labels[i].find_first_of("\r\n") != std::string::npos)
      {
        Fail(path, "label " + std::to_string(i) + " holds a line break, which a CSV row cannot hold");
      }
    }
  }
  if (system == CoordinateSystem::RAS && (format == FileFormat::Csv || format == FileFormat::ElastixPts))
  {
    Fail(path, ".csv, .txt and .pts files hold LPS points; only .fcsv and .mrk.json can state RAS");
  }
  if (pointsAsIndex && format != FileFormat::ElastixPts)
  {
    Fail(path, "only .pts files hold voxel indices");
  }
  if (pointsAsIndex && geometry == nullptr)
  {
    Fail(path, "writing voxel indices needs the image geometry; none was given");
  }
  if (pointsAsIndex)
  {
    ValidateGeometry(path, *geometry);
  }
}

std::string
LabelOf(const LandmarkSet & set, Eigen::Index row)
{
  return set.Labels.empty() ? std::string() : set.Labels[static_cast<std::size_t>(row)];
}

std::string
CsvField(const std::string & text)
{
  const bool needsQuotes = text.find_first_of(",\"") != std::string::npos || Trim(text) != text;
  if (!needsQuotes)
  {
    return text;
  }
  std::string quoted = "\"";
  for (char c : text)
  {
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return quoted + "\"";
}

void
WriteSlicerFcsv(std::ostream & out, const Eigen::MatrixXd & points, const LandmarkSet & set, CoordinateSystem system)
{
  out << "# Markups fiducial file version = 4.11\n"
      << "# CoordinateSystem = " << (system == CoordinateSystem::RAS ? "RAS" : "LPS") << "\n"
      << "# columns = " << SlicerFcsvColumns << "\n";
  for (Eigen::Index r = 0; r < points.rows(); ++r)
  {
    // Slicer's defaults: orientation angle 0 about z (ow,ox,oy,oz = 0,0,0,1), visible, selected, unlocked.
    out << r + 1 << ',' << points(r, 0) << ',' << points(r, 1) << ',' << points(r, 2) << ",0,0,0,1,1,1,0,"
        << CsvField(LabelOf(set, r)) << ",,\n";
  }
}

void
WriteSlicerMarkupsJson(std::ostream & out,
                       const Eigen::MatrixXd & points,
                       const LandmarkSet & set,
                       CoordinateSystem system)
{
  nlohmann::ordered_json controlPoints = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < points.rows(); ++r)
  {
    controlPoints.push_back({ { "id", std::to_string(r + 1) },
                              { "label", LabelOf(set, r) },
                              { "position", { points(r, 0), points(r, 1), points(r, 2) } },
                              { "positionStatus", "defined" } });
  }
  nlohmann::ordered_json markup = { { "type", "Fiducial" },
                                    { "coordinateSystem", system == CoordinateSystem::RAS ? "RAS" : "LPS" },
                                    { "coordinateUnits", "mm" },
                                    { "controlPoints", controlPoints } };
  const nlohmann::ordered_json root = { { "@schema", MarkupsSchema },
                                        { "markups", nlohmann::ordered_json::array({ markup }) } };
  // nlohmann writes the shortest text that reads back to the same double.
  out << root.dump(2) << '\n';
}

} // namespace

bool
LabelsAreNumbers(const std::vector<std::string> & labels)
{
  return !labels.empty() && std::all_of(labels.begin(),
                                        labels.end(),
                                        [](const std::string & label)
                                        {
                                          double value = 0.0;
                                          const char * end = label.data() + label.size();
                                          const auto [last, error] = std::from_chars(label.data(), end, value);
                                          return !label.empty() && error == std::errc() && last == end &&
                                                 std::isfinite(value);
                                        });
}

namespace
{
void
WritePointCsv(std::ostream & out, const Eigen::MatrixXd & points, const LandmarkSet & set)
{
  if (set.Times.size() != 0)
  {
    // antsApplyTransformsToPoints: x,y,z,t first; further numeric columns pass through, text ones cannot.
    const bool withLabels = LabelsAreNumbers(set.Labels);
    out << (withLabels ? "x,y,z,t,label\n" : "x,y,z,t\n");
    for (Eigen::Index r = 0; r < points.rows(); ++r)
    {
      out << points(r, 0) << ',' << points(r, 1) << ',' << points(r, 2) << ',' << set.Times[r];
      out << (withLabels ? "," + LabelOf(set, r) : std::string()) << '\n';
    }
    return;
  }
  out << "x,y,z,label\n";
  for (Eigen::Index r = 0; r < points.rows(); ++r)
  {
    out << points(r, 0) << ',' << points(r, 1) << ',' << points(r, 2) << ',' << CsvField(LabelOf(set, r)) << '\n';
  }
}

void
WriteElastixPts(std::ostream & out, const Eigen::MatrixXd & points, bool pointsAsIndex)
{
  out << (pointsAsIndex ? "index" : "point") << '\n' << points.rows() << '\n';
  for (Eigen::Index r = 0; r < points.rows(); ++r)
  {
    out << points(r, 0) << ' ' << points(r, 1) << ' ' << points(r, 2) << '\n';
  }
}

/** For fixed row i, the moving row that pairs with it: by label when both files name every point uniquely with the
 * same names in a different order, by order otherwise. */
std::vector<Eigen::Index>
MovingRowsForFixed(const std::string & fixedPath,
                   const std::vector<std::string> & fixedLabels,
                   const std::string & movingPath,
                   const std::vector<std::string> & movingLabels,
                   LandmarkPairing pairing)
{
  std::vector<Eigen::Index> byOrder(fixedLabels.size());
  std::iota(byOrder.begin(), byOrder.end(), Eigen::Index{ 0 });
  const auto hasEmpty = [](const std::vector<std::string> & labels)
  { return std::any_of(labels.begin(), labels.end(), [](const std::string & label) { return label.empty(); }); };
  if (pairing == LandmarkPairing::ByOrder || fixedLabels.size() != movingLabels.size() || hasEmpty(fixedLabels) ||
      hasEmpty(movingLabels))
  {
    return byOrder;
  }
  std::map<std::string, Eigen::Index> movingRow;
  std::set<std::string> fixedSet(fixedLabels.begin(), fixedLabels.end());
  for (std::size_t r = 0; r < movingLabels.size(); ++r)
  {
    movingRow.emplace(movingLabels[r], static_cast<Eigen::Index>(r));
  }
  // Repeated labels cannot pair anything: by order.
  if (movingRow.size() != movingLabels.size() || fixedSet.size() != fixedLabels.size())
  {
    return byOrder;
  }
  std::vector<std::string> onlyFixed;
  std::vector<std::string> onlyMoving;
  for (const std::string & label : fixedLabels)
  {
    if (movingRow.count(label) == 0)
    {
      onlyFixed.push_back(label);
    }
  }
  for (const std::string & label : movingLabels)
  {
    if (fixedSet.count(label) == 0)
    {
      onlyMoving.push_back(label);
    }
  }
  // No label in common (Slicer names the points of two markups nodes F-1, F-2, ... and M-1, M-2, ...): by order.
  if (onlyFixed.size() == fixedLabels.size())
  {
    return byOrder;
  }
  if (!onlyFixed.empty())
  {
    // Some labels pair and some do not: a renamed or mistyped landmark, which pairing by order would silently
    // attach to another point.
    const auto list = [](const std::vector<std::string> & labels)
    {
      std::string text;
      for (std::size_t k = 0; k < labels.size() && k < 10; ++k)
      {
        text += (k ? ", '" : "'") + labels[k].substr(0, 60) + "'";
      }
      return labels.size() > 10 ? text + " and " + std::to_string(labels.size() - 10) + " more" : text;
    };
    throw InputError(fixedPath + " and " + movingPath + ": the landmark labels do not match: " + list(onlyFixed) +
                     " only in " + fixedPath + ", " + list(onlyMoving) + " only in " + movingPath +
                     " (the other labels pair up); rename them to match, or pair the points by their order with "
                     "--pair-by-order");
  }
  std::vector<Eigen::Index> byLabel;
  for (const std::string & label : fixedLabels)
  {
    byLabel.push_back(movingRow.at(label));
  }
  return byLabel;
}
} // namespace

LandmarkSet
ReadLandmarkSet(const std::string & path, const ImageGeometry * geometry, TransformixPoint transformixPoint)
{
  const FileFormat format = FormatOf(path);
  const std::string text = ReadWholeFile(path);
  switch (format)
  {
    case FileFormat::SlicerFcsv:
      return ReadSlicerFcsv(path, text);
    case FileFormat::SlicerJson:
      return ReadSlicerMarkupsJson(path, text);
    case FileFormat::Csv:
      return HasExtension(path, ".txt") && IsTransformixOutput(text)
               ? ReadTransformixOutput(path, text, transformixPoint)
               : ReadPointCsv(path, text);
    case FileFormat::ElastixPts:
      return ReadElastixPts(path, text, geometry);
  }
  Fail(path, "unknown landmark file format");
}

void
WriteLandmarkSet(const std::string & path,
                 const LandmarkSet & set,
                 CoordinateSystem system,
                 bool pointsAsIndex,
                 const ImageGeometry * geometry)
{
  const FileFormat format = FormatOf(path);
  ValidateForWriting(path, set, format, system, pointsAsIndex, geometry);
  const Eigen::MatrixXd points = pointsAsIndex                     ? PhysicalToIndex(set.Points, *geometry)
                                 : system == CoordinateSystem::RAS ? FlipRASLPS(set.Points)
                                                                   : set.Points;
  try
  {
    AtomicOutputFile output(path);
    std::ostream & out = output.Stream();
    out << std::setprecision(std::numeric_limits<double>::max_digits10);
    switch (format)
    {
      case FileFormat::SlicerFcsv:
        WriteSlicerFcsv(out, points, set, system);
        break;
      case FileFormat::SlicerJson:
        WriteSlicerMarkupsJson(out, points, set, system);
        break;
      case FileFormat::Csv:
        WritePointCsv(out, points, set);
        break;
      case FileFormat::ElastixPts:
        WriteElastixPts(out, points, pointsAsIndex);
        break;
    }
    output.Commit();
  }
  catch (const InputError & error)
  {
    RethrowNamingPath(path, error);
  }
}

LandmarkPairs
ReadLandmarkPairs(const std::string & pairsPath)
{
  LandmarkPairTable table;
  try
  {
    table = ReadLandmarkPairTable(pairsPath);
  }
  catch (const InputError & error)
  {
    RethrowNamingPath(pairsPath, error);
  }
  return { PadTo3D(table.Fixed), PadTo3D(table.Moving), table.Labels };
}

LandmarkPairs
ReadLandmarkPairs(const std::string & fixedPath,
                  const std::string & movingPath,
                  const ImageGeometry * geometry,
                  LandmarkPairing pairing)
{
  return ReadLandmarkPairs(fixedPath, movingPath, geometry, geometry, pairing);
}

LandmarkPairs
ReadLandmarkPairs(const std::string & fixedPath,
                  const std::string & movingPath,
                  const ImageGeometry * fixedGeometry,
                  const ImageGeometry * movingGeometry,
                  LandmarkPairing pairing)
{
  const LandmarkSet fixed = ReadLandmarkSet(fixedPath, fixedGeometry);
  const LandmarkSet moving = ReadLandmarkSet(movingPath, movingGeometry);
  if (fixed.Points.rows() != moving.Points.rows())
  {
    throw InputError(fixedPath + " and " + movingPath + ": landmark count mismatch, " +
                     std::to_string(fixed.Points.rows()) + " fixed landmarks but " +
                     std::to_string(moving.Points.rows()) + " moving landmarks");
  }
  const std::vector<Eigen::Index> movingRows =
    MovingRowsForFixed(fixedPath, fixed.Labels, movingPath, moving.Labels, pairing);
  LandmarkPairs pairs;
  pairs.Fixed = fixed.Points;
  pairs.Moving.resize(moving.Points.rows(), 3);
  for (Eigen::Index r = 0; r < pairs.Fixed.rows(); ++r)
  {
    const Eigen::Index m = movingRows[static_cast<std::size_t>(r)];
    pairs.Moving.row(r) = moving.Points.row(m);
    const std::string & fixedLabel = fixed.Labels[static_cast<std::size_t>(r)];
    pairs.Labels.push_back(fixedLabel.empty() ? moving.Labels[static_cast<std::size_t>(m)] : fixedLabel);
  }
  return pairs;
}

} // namespace foldfree
