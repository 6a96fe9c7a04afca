#include "ffVersion.h"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <tbb/version.h>

#include <sstream>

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
  return text.str();
}

} // namespace foldfree
