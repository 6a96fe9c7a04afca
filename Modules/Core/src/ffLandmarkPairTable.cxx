#include "ffLandmarkPairTable.h"
#include "ffAtomicOutputFile.h"
#include "ffCSVFields.h"
#include "ffInputError.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace foldfree
{
namespace
{
constexpr const char * Axes[] = { "x", "y", "z" };
} // namespace

LandmarkPairTable
ReadLandmarkPairTable(const std::string & path)
{
  std::string contents;
  const std::string unreadable = ReadTableFile(path, contents);
  if (!unreadable.empty())
  {
    throw InputError("landmark file '" + path + "': " + unreadable);
  }
  std::istringstream file(contents);
  const auto fail = [&](std::size_t line, const std::string & what)
  {
    std::ostringstream message;
    message << "landmark file '" << path << "'";
    if (line > 0)
    {
      message << " line " << line;
    }
    message << ": " << what;
    throw InputError(message.str());
  };

  std::size_t lineNumber = 0;
  std::vector<std::string> header;
  ReadCSVRecord(file, lineNumber, header);
  if (header.empty())
  {
    fail(0, "no header row (expected fixed_x,fixed_y,fixed_z,moving_x,moving_y,moving_z)");
  }
  std::map<std::string, std::size_t> columns;
  for (std::size_t c = 0; c < header.size(); ++c)
  {
    if (!columns.emplace(header[c], c).second)
    {
      fail(lineNumber, "column '" + header[c] + "' appears twice in the header");
    }
  }
  LandmarkPairTable table;
  table.Dimension = columns.count("fixed_z") || columns.count("moving_z") ? 3 : 2;
  std::vector<std::size_t> coordinateColumns;
  for (const char * set : { "fixed", "moving" })
  {
    for (unsigned int d = 0; d < table.Dimension; ++d)
    {
      const std::string name = std::string(set) + "_" + Axes[d];
      const auto found = columns.find(name);
      if (found == columns.end())
      {
        fail(lineNumber,
             "missing column '" + name + "' in the header (expected fixed_x,fixed_y" +
               (table.Dimension == 3 ? ",fixed_z" : "") + ",moving_x,moving_y" +
               (table.Dimension == 3 ? ",moving_z" : "") + " and optionally label)");
      }
      coordinateColumns.push_back(found->second);
    }
  }
  const auto labelColumn = columns.find("label");

  std::vector<std::vector<double>> rows;
  std::vector<std::string> fields;
  while (ReadCSVRecord(file, lineNumber, fields))
  {
    if (fields.size() != header.size())
    {
      fail(lineNumber, std::to_string(fields.size()) + " fields, but the header has " + std::to_string(header.size()));
    }
    std::vector<double> values;
    for (std::size_t c : coordinateColumns)
    {
      const std::string & text = fields[c];
      char * end = nullptr;
      errno = 0;
      const double value = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value))
      {
        fail(lineNumber, "column '" + header[c] + "': '" + text + "' is not a finite number");
      }
      values.push_back(value);
    }
    rows.push_back(std::move(values));
    table.Labels.push_back(labelColumn == columns.end() ? std::string() : fields[labelColumn->second]);
  }
  if (rows.empty())
  {
    fail(0, "the header is followed by no landmark rows");
  }
  const Eigen::Index count = static_cast<Eigen::Index>(rows.size());
  table.Fixed.resize(count, table.Dimension);
  table.Moving.resize(count, table.Dimension);
  for (Eigen::Index r = 0; r < count; ++r)
  {
    for (unsigned int d = 0; d < table.Dimension; ++d)
    {
      table.Fixed(r, d) = rows[r][d];
      table.Moving(r, d) = rows[r][table.Dimension + d];
    }
  }
  return table;
}

void
WriteLandmarkPairTable(const std::string & path, const LandmarkPairTable & table)
{
  if (table.Fixed.rows() != table.Moving.rows() || table.Fixed.cols() != table.Dimension ||
      table.Moving.cols() != table.Dimension)
  {
    throw InputError("landmark table for '" + path + "': fixed and moving sets differ in size");
  }
  AtomicOutputFile output(path);
  std::ostream & out = output.Stream();
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (const char * set : { "fixed", "moving" })
  {
    for (unsigned int d = 0; d < table.Dimension; ++d)
    {
      out << set << '_' << Axes[d] << ',';
    }
  }
  out << "label\n";
  for (Eigen::Index r = 0; r < table.Fixed.rows(); ++r)
  {
    for (const Eigen::MatrixXd * set : { &table.Fixed, &table.Moving })
    {
      for (unsigned int d = 0; d < table.Dimension; ++d)
      {
        out << (*set)(r, d) << ',';
      }
    }
    out << (static_cast<std::size_t>(r) < table.Labels.size() ? table.Labels[r] : std::string()) << '\n';
  }
  output.Commit();
}

} // namespace foldfree
