#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace foldfree
{

/** What keeps `path` from being read as an input file, in the words a message needs, or "" when nothing does: "no
 * such file", "is a folder, not a file", "is not a regular file" (a device, a pipe), "cannot be read (permissions?)".
 * A folder is never reported as missing. */
inline std::string
InputFileProblem(const std::string & path)
{
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status))
  {
    return "no such file";
  }
  if (std::filesystem::is_directory(status))
  {
    return "is a folder, not a file";
  }
  if (!std::filesystem::is_regular_file(status))
  {
    return "is not a regular file";
  }
  if (!std::ifstream(path, std::ios::binary))
  {
    return "cannot be read (permissions?)";
  }
  return {};
}

} // namespace foldfree
