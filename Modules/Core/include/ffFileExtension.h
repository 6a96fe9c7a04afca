#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace foldfree
{

/** `text` in lower case (ASCII): file extensions, option words and header keys are matched whatever their case. */
inline std::string
LowerCase(std::string text)
{
  std::transform(
    text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/** The extension of `path` in lower case, with its dot (".vtu"; "" when there is none): file formats are chosen by
 * extension, whatever its case. */
inline std::string
LowerCaseExtension(const std::string & path)
{
  return LowerCase(std::filesystem::path(path).extension().string());
}

/** Whether the file name of `path` ends with `suffix` (lower case, with its dot), whatever the name's case: for the
 * compound extensions a single extension cannot tell (".nii.gz", ".mrk.json"). */
inline bool
HasExtension(const std::string & path, const std::string & suffix)
{
  const std::string name = LowerCase(std::filesystem::path(path).filename().string());
  return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

} // namespace foldfree
