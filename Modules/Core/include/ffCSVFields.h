#pragma once

// The comma-separated text of the landmark and constraint tables: fields trimmed of blanks, quotes removed.
#include <istream>
#include <sstream>
#include <string>
#include <vector>

namespace foldfree
{

/** `text` without leading and trailing blanks (space, tab, CR), and without one pair of surrounding double quotes. */
inline std::string
TrimCSVField(const std::string & text)
{
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos)
  {
    return {};
  }
  const auto last = text.find_last_not_of(" \t\r");
  std::string trimmed = text.substr(first, last - first + 1);
  if (trimmed.size() >= 2 && trimmed.front() == '"' && trimmed.back() == '"')
  {
    trimmed = trimmed.substr(1, trimmed.size() - 2);
  }
  return trimmed;
}

/** The trimmed fields of one line; a trailing comma gives a last empty field. */
inline std::vector<std::string>
SplitCSVFields(const std::string & line)
{
  std::vector<std::string> fields;
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, ','))
  {
    fields.push_back(TrimCSVField(field));
  }
  if (!line.empty() && line.back() == ',')
  {
    fields.emplace_back();
  }
  return fields;
}

/** The message prefix of a table file's errors: "WHAT 'PATH'", with " line N" when `line` > 0, then ": ". */
inline std::string
CSVErrorPrefix(const std::string & what, const std::string & path, std::size_t line)
{
  return what + " '" + path + "'" + (line > 0 ? " line " + std::to_string(line) : std::string()) + ": ";
}

/** Reads the next record of a CSV stream into `fields` (SplitCSVFields), skipping blank lines and lines starting with
 * #; `lineNumber` counts every line read, so messages can name the record's line. False at the end of the stream. */
inline bool
ReadCSVRecord(std::istream & stream, std::size_t & lineNumber, std::vector<std::string> & fields)
{
  std::string line;
  while (std::getline(stream, line))
  {
    ++lineNumber;
    const std::string trimmed = TrimCSVField(line);
    if (!trimmed.empty() && trimmed.front() != '#')
    {
      fields = SplitCSVFields(trimmed);
      return true;
    }
  }
  return false;
}

} // namespace foldfree
