#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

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

/** The names of the entries of `folder`, sorted: a test compares them before and after a run to prove it left
 * nothing behind. */
inline std::vector<std::string>
FilesIn(const std::filesystem::path & folder)
{
  std::vector<std::string> names;
  for (const auto & entry : std::filesystem::directory_iterator(folder))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

/** A suite-wide output folder name unique to this test process. CTest runs every discovered test in its own
 * process, in parallel, so a folder shared by a suite would be removed by one process while another writes in
 * it; the gtest filter names the test(s) this process runs. */
inline std::string
SuiteOutputName(const std::string & name)
{
  std::string filter = ::testing::GTEST_FLAG(filter);
  for (char & c : filter)
  {
    const bool safe = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.';
    c = safe ? c : '_';
  }
  return filter.empty() || filter == "_" ? name : name + "." + filter;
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

/** The Debian package whose data.tar.gz holds CGAL's real meshes (femur.off, hand.off, ...). */
inline const char * const CGALDataPackage = "libcgal-demo";

/** Extracts data/meshes/<meshName> from libcgal-demo's data.tar.gz into a fresh output folder `folder` (one per
 * test: CTest may run tests in parallel) and returns its path, or "" when the package or the file is missing. */
inline std::string
ExtractCGALMesh(const std::string & meshName, const std::string & folder)
{
  const std::string archive = PackageFile(CGALDataPackage, "data.tar.gz");
  if (archive.empty())
  {
    return {};
  }
  const std::filesystem::path directory = TestOutputDirectory(folder);
  const std::string command =
    "tar -xzf '" + archive + "' -C '" + directory.string() + "' data/meshes/" + meshName + " 2>/dev/null";
  if (std::system(command.c_str()) != 0)
  {
    return {};
  }
  const std::filesystem::path path = directory / "data" / "meshes" / meshName;
  return std::filesystem::is_regular_file(path) ? path.string() : std::string();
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
