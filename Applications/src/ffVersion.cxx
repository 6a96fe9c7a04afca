#include "ffVersion.h"
#include "ffInstructionSet.h"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <tbb/version.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

namespace foldfree
{

std::string
VersionString()
{
  return FOLDFREE_VERSION;
}

std::string
ExtendedVersionString()
{
  std::ostringstream text;
  text << "foldfree " << FOLDFREE_VERSION << "\n"
       << "  modules: " << FOLDFREE_MODULES << "\n"
       << "  Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION << "\n"
       << "  oneTBB " << TBB_VERSION_MAJOR << "." << TBB_VERSION_MINOR << "\n"
       << "  CLI11 " << CLI11_VERSION << "\n"
       << "  nlohmann-json " << NLOHMANN_JSON_VERSION_MAJOR << "." << NLOHMANN_JSON_VERSION_MINOR << "."
       << NLOHMANN_JSON_VERSION_PATCH << "\n"
#if defined(__clang__)
       << "  compiler: clang " << __clang_version__ << "\n"
#elif defined(__GNUC__)
       << "  compiler: GCC " << __VERSION__ << "\n"
#endif
       << "  built with CMake " << FOLDFREE_CMAKE_VERSION << ", " << FOLDFREE_BUILD_TYPE << "\n";
  // The radial-term loop's paths (ffInstructionSet.h): which this CPU runs, and which one runs.
  std::string runs;
  for (const InstructionSet set : SupportedInstructionSets())
  {
    runs += (runs.empty() ? "" : ", ") + InstructionSetName(set);
  }
  text << "  CPU: " << CPUModelName() << "\n"
       << "  instruction sets: " << runs << "; active " << InstructionSetName(ActiveInstructionSet())
       << " (FOLDFREE_INSTRUCTION_SET forces one)\n";
  return text.str();
}

std::string
DataDirectory()
{
  namespace fs = std::filesystem;
  if (const char * fromEnvironment = std::getenv("FOLDFREE_DATA_DIR"); fromEnvironment && *fromEnvironment)
  {
    return fromEnvironment;
  }
  std::error_code error;
  const fs::path executable = fs::read_symlink("/proc/self/exe", error);
  return (executable.parent_path().parent_path() / "share" / "foldfree").lexically_normal().string();
}

} // namespace foldfree
