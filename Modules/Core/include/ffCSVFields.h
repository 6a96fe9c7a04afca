#pragma once

// The comma-separated text of the landmark and constraint tables: fields trimmed of blanks, quotes removed.
#include "ffInputFileCheck.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <istream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace foldfree
{

/** `text` as its lines mean it: a UTF-8 byte order mark (spreadsheet programs begin CSV files with one) is dropped,
 * and CR LF (Windows) and a lone CR (classic Mac OS, some spreadsheet exports) end a line as LF does. */
inline std::string
NormalizeTableText(const std::string & text)
{
  const std::size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  std::string normalized;
  normalized.reserve(text.size() - start);
  for (std::size_t i = start; i < text.size(); ++i)
  {
    if (text[i] != '\r')
    {
      normalized += text[i];
    }
    else if (i + 1 == text.size() || text[i + 1] != '\n')
    {
      normalized += '\n';
    }
  }
  return normalized;
}

/** Reads the table file `path` whole into `text` (NormalizeTableText). Returns what is wrong, or "": "no such file",
 * "is a folder, not a file", "cannot be read (permissions?)", a NUL byte (naming its line). */
inline std::string
ReadTableFile(const std::string & path, std::string & text)
{
  const std::string problem = InputFileProblem(path);
  if (!problem.empty())
  {
    return problem;
  }
  std::ifstream file(path, std::ios::binary);
  std::ostringstream contents;
  if (!file || !(contents << file.rdbuf()) || file.bad())
  {
    // An empty file reads no characters, which sets failbit on `contents`: it is a file without rows, not unreadable.
    std::error_code error;
    if (file && std::filesystem::file_size(path, error) == 0)
    {
      text.clear();
      return {};
    }
    return "cannot be read (permissions?)";
  }
  text = NormalizeTableText(contents.str());
  // A NUL byte ends a field for the C parsers underneath: the rest of its row would be read as missing.
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos)
  {
    const std::size_t line = 1 + std::size_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(nul), '\n'));
    text.clear();
    return "line " + std::to_string(line) + " holds a NUL byte: not a text table";
  }
  return {};
}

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
