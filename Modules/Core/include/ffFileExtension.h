#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace foldfree
{

/** The extension of `path` in lower case, with its dot (".vtu"; "" when there is none): file formats are chosen by
 * extension, whatever its case. */
inline std::string
LowerCaseExtension(const std::string & path)
{
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(),
                 extension.end(),
                 extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

} // namespace foldfree
