#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace foldfree::testing
{

/** A file shipped under Data/ of this checkout. */
inline std::string
DataPath(const std::string & relative)
{
  return std::string(FOLDFREE_DATA_DIR) + "/" + relative;
}

/** A fresh, empty folder under the build tree's Testing/Temporary for one test's outputs. */
inline std::filesystem::path
TestOutputDirectory(const std::string & name)
{
  const std::filesystem::path directory = std::filesystem::path(FOLDFREE_TEST_OUTPUT_DIR) / name;
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  return directory;
}

/** The installed path of `fileName` from Debian package `package` (`dpkg -L`), or "" if the package or
 * the file is not installed. Tests skip with GTEST_SKIP() naming the package when this is empty. */
inline std::string
PackageFile(const std::string & package, const std::string & fileName)
{
  const std::string command = "dpkg -L " + package + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE *)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe)
  {
    return {};
  }
  std::array<char, 4096> buffer{};
  std::string found;
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe.get()))
  {
    std::string line(buffer.data());
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r'))
    {
      line.pop_back();
    }
    if (std::filesystem::path(line).filename() == fileName && std::filesystem::is_regular_file(line))
    {
      found = line;
      break;
    }
  }
  return found;
}

/** Whole contents of a text file. */
inline std::string
ReadText(const std::filesystem::path & path)
{
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

} // namespace foldfree::testing
