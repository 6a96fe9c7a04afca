# C as well as CXX: ITK's HDF5 module runs a C try_compile, and a CXX-only project fails to configure.
cmake_minimum_required(VERSION 3.18)
project(FoldFree VERSION 0.1.0 DESCRIPTION "Foldover-free landmark deformation" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Pulled into another project with add_subdirectory, FoldFree builds its libraries (and the command) only: no tests, no
# benchmarks, no CPack configuration of its own, whatever the parent's BUILD_TESTING says.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(FOLDFREE_IS_TOP_LEVEL ON)
else()
  set(FOLDFREE_IS_TOP_LEVEL OFF)
endif()
option(FOLDFREE_BUILD_BENCHMARKS "Build the benchmarks under Testing/Benchmark (run them by hand; not part of CTest)"
  ${FOLDFREE_IS_TOP_LEVEL})
if(FOLDFREE_IS_TOP_LEVEL)
  option(BUILD_TESTING "Build the GoogleTest drivers and register them with CTest" ON)
else()
  option(FOLDFREE_BUILD_TESTING "Build FoldFree's tests although it is a subproject" OFF)
  set(BUILD_TESTING ${FOLDFREE_BUILD_TESTING})
endif()
option(FOLDFREE_BUILD_APPLICATIONS "Build the foldfree command" ON)
option(FOLDFREE_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(FOLDFREE_USE_CCACHE "Compile through ccache when it is installed" ON)
# An explicit library type (ITK's default): static FoldFree libraries, so the installed foldfree command needs no
# library path of its own; FoldFreeConfig.cmake finds their private dependencies for a consumer.
option(BUILD_SHARED_LIBS "Build the FoldFree libraries as shared libraries" OFF)
option(FOLDFREE_BUILD_FUZZERS "Build the libFuzzer targets under Testing/Fuzz (clang; the sanitizer build turns it on)" OFF)

if(FOLDFREE_USE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(FOLDFREE_CCACHE ccache)
  if(FOLDFREE_CCACHE)
    set(CMAKE_C_COMPILER_LAUNCHER ${FOLDFREE_CCACHE})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${FOLDFREE_CCACHE})
  endif()
endif()

include(GNUInstallDirs)
set(FOLDFREE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/FoldFree)
set(FOLDFREE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/foldfree)
# An installed shared build finds its libraries next to itself, wherever the prefix is.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
include(Modules/FoldFreeModule.cmake)

# Phase 1: every module declares itself (options, dependencies) before any package is searched.
foreach(module IN LISTS FOLDFREE_MODULE_ORDER)
  if(EXISTS ${PROJECT_SOURCE_DIR}/Modules/${module}/module.cmake)
    include(${PROJECT_SOURCE_DIR}/Modules/${module}/module.cmake)
  endif()
endforeach()

if(BUILD_TESTING)
  enable_testing()
  foldfree_find_external(Testing GTest)
  include(GoogleTest)
endif()
if(FOLDFREE_BUILD_APPLICATIONS)
  foldfree_find_external(Applications CLI11)
  foldfree_find_external(Applications nlohmann_json)
endif()

# Phase 2: find what the enabled modules need (this is where ITK's use file is included, before any
# add_subdirectory), then build the modules in dependency order.
foldfree_configure_modules(FOLDFREE_ENABLED_MODULES)
message(STATUS "FoldFree modules: ${FOLDFREE_ENABLED_MODULES}")

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
foreach(module IN LISTS FOLDFREE_ENABLED_MODULES)
  add_subdirectory(Modules/${module})
  foldfree_install_module(${module})
endforeach()
if(FOLDFREE_BUILD_APPLICATIONS)
  add_subdirectory(Applications)
endif()
if(BUILD_TESTING)
  add_subdirectory(Testing/Install)
endif()
if(FOLDFREE_BUILD_FUZZERS)
  add_subdirectory(Testing/Fuzz)
endif()
if(FOLDFREE_BUILD_BENCHMARKS AND FOLDFREE_MODULE_Registration)
  add_subdirectory(Testing/Benchmark)
endif()

include(CMake/FoldFreePackaging.cmake)
if(FOLDFREE_IS_TOP_LEVEL)
  # `cpack -G DEB` in the build folder (see CMake/FoldFreePackaging.cmake).
  include(CPack)
endif()
