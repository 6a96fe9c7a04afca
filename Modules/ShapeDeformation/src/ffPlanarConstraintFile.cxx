#include "ffPlanarConstraintFile.h"

#include "ffCSVFields.h"
#include "ffInputError.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <array>
#include <map>

namespace foldfree
{

PlanarConstraints
ReadPlanarConstraints(const std::string & path)
{
  const auto fail = [&path](std::size_t line, const std::string & what)
  { throw InputError(CSVErrorPrefix("constraints file", path, line) + what); };
  std::string contents;
  const std::string unreadable = ReadTableFile(path, contents);
  if (!unreadable.empty())
  {
    fail(0, unreadable);
  }
  std::istringstream file(contents);
  const char * const names[4] = { "x", "y", "target_x", "target_y" };
  std::size_t lineNumber = 0;
  std::vector<std::string> fields;
  std::map<std::string, std::size_t> columns;
  std::vector<std::array<double, 4>> rows;
  while (ReadCSVRecord(file, lineNumber, fields))
  {
    if (columns.empty())
    {
      for (std::size_t c = 0; c < fields.size(); ++c)
      {
        columns[fields[c]] = c;
      }
      for (const char * name : names)
      {
        if (!columns.count(name))
        {
          fail(lineNumber, std::string("no column '") + name + "' in the header (expected x,y,target_x,target_y)");
        }
      }
      continue;
    }
    std::array<double, 4> row{};
    for (int k = 0; k < 4; ++k)
    {
      const std::size_t c = columns[names[k]];
      const std::string text = c < fields.size() ? fields[c] : std::string();
      char * end = nullptr;
      errno = 0;
      row[std::size_t(k)] = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(row[std::size_t(k)]))
      {
        fail(lineNumber, std::string("field '") + names[k] + "' = '" + text + "' is not a finite number");
      }
    }
    rows.push_back(row);
  }
  if (columns.empty())
  {
    fail(0, "no header row (expected x,y,target_x,target_y)");
  }
  if (rows.empty())
  {
    fail(0, "no constraint rows");
  }
  PlanarConstraints constraints;
  constraints.Sources.resize(Eigen::Index(rows.size()), 2);
  constraints.Targets.resize(Eigen::Index(rows.size()), 2);
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    constraints.Sources.row(Eigen::Index(r)) << rows[r][0], rows[r][1];
    constraints.Targets.row(Eigen::Index(r)) << rows[r][2], rows[r][3];
  }
  return constraints;
}

} // namespace foldfree
