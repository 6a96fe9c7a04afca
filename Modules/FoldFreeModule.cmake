# FoldFree's module system: the meaning of ITK's itk_module()/itk-module.cmake, written for an installed ITK.
#
# Debian's ITK ships no ITKModuleMacros.cmake, so ITK's own machinery cannot be used outside an ITK build tree.
# Each module folder holds a `module.cmake` that declares the module (phase 1, read by the top-level
# CMakeLists.txt before any package is searched), and a `CMakeLists.txt` that builds it (phase 2, after the
# external packages of every enabled module were found and ITK's use file was included).

# The order of DESIGN.md's layout table. A module may depend only on modules listed before it.
set(FOLDFREE_MODULE_ORDER
    Core
    Registration
    Visualization
    TetMesh
    Sparse
    Parameterization
    ShapeDeformation
    MeshProcessing)

# Debian package that provides each external dependency; used in the message when one is missing.
set(FOLDFREE_EXTERNAL_PACKAGE_Eigen3 "libeigen3-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_TBB "libtbb-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_GTest "libgtest-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_ITK "libinsighttoolkit5-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_VTK "libvtk9-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_OpenVDB "libopenvdb-dev libboost-iostreams-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_TetGen "libtet1.5-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_CLI11 "libcli11-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_nlohmann_json "nlohmann-json3-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_Spectra "libspectra-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_maxflow "libmaxflow-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_nanoflann "libnanoflann-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_CHOLMOD "libsuitesparse-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_benchmark "libbenchmark-dev")
set(FOLDFREE_EXTERNAL_PACKAGE_CGAL "libcgal-dev")

#[[
foldfree_module(<Name>
  DOCUMENTATION "<one paragraph>"
  [DEPENDS <FoldFree modules>]
  [EXTERNAL <external packages>]
  [TEST_DEPENDS <external packages only the tests need>]
  [COMPONENTS_<External> <components>])

Declares a module. Called from Modules/<Name>/module.cmake; creates the option FOLDFREE_MODULE_<Name>.
#]]
function(foldfree_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "DOCUMENTATION" "DEPENDS;EXTERNAL;TEST_DEPENDS;COMPONENTS_ITK;COMPONENTS_VTK")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "foldfree_module(${name}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  list(FIND FOLDFREE_MODULE_ORDER ${name} position)
  if(position LESS 0)
    message(FATAL_ERROR "foldfree_module(${name}): not a module of DESIGN.md's layout (${FOLDFREE_MODULE_ORDER})")
  endif()
  foreach(dependency IN LISTS arg_DEPENDS)
    list(FIND FOLDFREE_MODULE_ORDER ${dependency} dependencyPosition)
    if(dependencyPosition LESS 0 OR NOT dependencyPosition LESS position)
      message(FATAL_ERROR "foldfree_module(${name}): may depend only on modules listed before it "
                          "(${FOLDFREE_MODULE_ORDER}), not on ${dependency}")
    endif()
  endforeach()
  option(FOLDFREE_MODULE_${name} "Build the FoldFree ${name} module: ${arg_DOCUMENTATION}" ON)
  set_property(GLOBAL APPEND PROPERTY FOLDFREE_DECLARED_MODULES ${name})
  set_property(GLOBAL PROPERTY FOLDFREE_MODULE_${name}_DEPENDS "${arg_DEPENDS}")
  set_property(GLOBAL PROPERTY FOLDFREE_MODULE_${name}_EXTERNAL "${arg_EXTERNAL}")
  set_property(GLOBAL PROPERTY FOLDFREE_MODULE_${name}_TEST_DEPENDS "${arg_TEST_DEPENDS}")
  set_property(GLOBAL PROPERTY FOLDFREE_MODULE_${name}_DOCUMENTATION "${arg_DOCUMENTATION}")
  set_property(GLOBAL APPEND PROPERTY FOLDFREE_COMPONENTS_ITK ${arg_COMPONENTS_ITK})
  set_property(GLOBAL APPEND PROPERTY FOLDFREE_COMPONENTS_VTK ${arg_COMPONENTS_VTK})
endfunction()

# Fails the configuration with what is missing, which Debian package brings it, and how to go without it.
function(foldfree_missing_external module external detail)
  set(package "${FOLDFREE_EXTERNAL_PACKAGE_${external}}")
  message(FATAL_ERROR
    "FoldFree module ${module} needs ${external}${detail}, which was not found.\n"
    "  Install it: apt-get install ${package}   (or run Applications/Scripts/install-dependencies.sh)\n"
    "  or configure without the module: -DFOLDFREE_MODULE_${module}=OFF")
endfunction()

# Finds one external dependency once, for the first module that asks; `module` only names it in errors.
macro(foldfree_find_external module external)
  if(NOT FOLDFREE_FOUND_${external})
    if("${external}" STREQUAL "Eigen3")
      find_package(Eigen3 3.4 QUIET NO_MODULE)
      set(_found ${Eigen3_FOUND})
      set(_detail " 3.4")
    elseif("${external}" STREQUAL "TBB")
      find_package(TBB QUIET CONFIG)
      set(_found ${TBB_FOUND})
      set(_detail "")
    elseif("${external}" STREQUAL "GTest")
      find_package(GTest QUIET CONFIG)
      set(_found ${GTest_FOUND})
      set(_detail "")
    elseif("${external}" STREQUAL "ITK")
      get_property(_components GLOBAL PROPERTY FOLDFREE_COMPONENTS_ITK)
      list(REMOVE_DUPLICATES _components)
      find_package(ITK 5.2 QUIET COMPONENTS ${_components})
      set(_found ${ITK_FOUND})
      set(_detail " 5.2 (components ${_components})")
      if(_found)
        # UseITK registers the IO factories as a directory property; without it image readers fail at run time.
        include(${ITK_USE_FILE})
      endif()
    elseif("${external}" STREQUAL "VTK")
      get_property(_components GLOBAL PROPERTY FOLDFREE_COMPONENTS_VTK)
      list(REMOVE_DUPLICATES _components)
      find_package(VTK 9.1 QUIET COMPONENTS ${_components})
      set(_found ${VTK_FOUND})
      set(_detail " 9.1 (components ${_components})")
    elseif("${external}" STREQUAL "OpenVDB")
      # Debian ships FindOpenVDB.cmake in the multiarch cmake/OpenVDB folder, not on CMake's default path.
      file(GLOB _openvdbModuleDirs "/usr/lib/*/cmake/OpenVDB" "/usr/lib/cmake/OpenVDB")
      list(APPEND CMAKE_MODULE_PATH ${_openvdbModuleDirs})
      find_package(OpenVDB QUIET)
      set(_found ${OpenVDB_FOUND})
      set(_detail " 10")
    elseif("${external}" STREQUAL "TetGen")
      # TetGen has no CMake configuration.
      find_path(TETGEN_INCLUDE_DIR tetgen.h)
      find_library(TETGEN_LIBRARY NAMES tet)
      if(TETGEN_INCLUDE_DIR AND TETGEN_LIBRARY AND NOT TARGET TetGen::TetGen)
        add_library(TetGen::TetGen UNKNOWN IMPORTED)
        set_target_properties(TetGen::TetGen PROPERTIES IMPORTED_LOCATION "${TETGEN_LIBRARY}"
          INTERFACE_INCLUDE_DIRECTORIES "${TETGEN_INCLUDE_DIR}" INTERFACE_COMPILE_DEFINITIONS TETLIBRARY)
      endif()
      if(TARGET TetGen::TetGen)
        set(_found TRUE)
      else()
        set(_found FALSE)
      endif()
      set(_detail " 1.5")
    elseif("${external}" STREQUAL "CLI11")
      find_package(CLI11 QUIET CONFIG)
      set(_found ${CLI11_FOUND})
      set(_detail "")
    elseif("${external}" STREQUAL "nlohmann_json")
      find_package(nlohmann_json 3 QUIET CONFIG)
      set(_found ${nlohmann_json_FOUND})
      set(_detail " 3")
    elseif("${external}" STREQUAL "Spectra")
      find_package(Spectra QUIET CONFIG)
      set(_found ${Spectra_FOUND})
      set(_detail "")
    elseif("${external}" STREQUAL "nanoflann")
      # Header-only; Debian's libnanoflann-dev ships nanoflannConfig.cmake (target nanoflann::nanoflann).
      find_package(nanoflann QUIET CONFIG)
      set(_found ${nanoflann_FOUND})
      set(_detail "")
    elseif("${external}" STREQUAL "CHOLMOD")
      # SuiteSparse 5 on Debian has no CMake configuration; Eigen's CholmodSupport includes <cholmod.h>.
      find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
      find_library(CHOLMOD_LIBRARY NAMES cholmod)
      if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND NOT TARGET SuiteSparse::CHOLMOD)
        add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
        set_target_properties(SuiteSparse::CHOLMOD PROPERTIES IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
          INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
      endif()
      if(TARGET SuiteSparse::CHOLMOD)
        set(_found TRUE)
      else()
        set(_found FALSE)
      endif()
      set(_detail "")
    elseif("${external}" STREQUAL "maxflow")
      # Debian's libmaxflow-dev (Boykov-Kolmogorov 3.0) has a pkg-config file but no CMake configuration.
      find_path(MAXFLOW_INCLUDE_DIR maxflow.h PATH_SUFFIXES maxflow-3.0)
      find_library(MAXFLOW_LIBRARY NAMES maxflow)
      if(MAXFLOW_INCLUDE_DIR AND MAXFLOW_LIBRARY AND NOT TARGET maxflow::maxflow)
        add_library(maxflow::maxflow UNKNOWN IMPORTED)
        set_target_properties(maxflow::maxflow PROPERTIES IMPORTED_LOCATION "${MAXFLOW_LIBRARY}"
          INTERFACE_INCLUDE_DIRECTORIES "${MAXFLOW_INCLUDE_DIR}")
      endif()
      if(TARGET maxflow::maxflow)
        set(_found TRUE)
      else()
        set(_found FALSE)
      endif()
      set(_detail " 3.0")
    elseif("${external}" STREQUAL "CGAL")
      # Header-only CGAL 5.5 (its CGALConfig.cmake defines CGAL::CGAL with GMP/MPFR).
      find_package(CGAL QUIET CONFIG)
      set(_found ${CGAL_FOUND})
      set(_detail " ${CGAL_VERSION}")
    elseif("${external}" STREQUAL "benchmark")
      find_package(benchmark QUIET CONFIG)
      set(_found ${benchmark_FOUND})
      set(_detail "")
    else()
      message(FATAL_ERROR "foldfree_find_external: no rule to find '${external}' (asked by module ${module})")
    endif()
    if(NOT _found)
      foldfree_missing_external(${module} ${external} "${_detail}")
    endif()
    set(FOLDFREE_FOUND_${external} TRUE)
  endif()
endmacro()

# Phase 1 -> 2: checks the options against the declared dependencies, finds every external package the
# enabled modules need (ITK first, in this directory scope, so that ITK_USE_FILE applies to all modules) and
# returns the enabled modules in dependency order.
macro(foldfree_configure_modules enabledModulesVariable)
  get_property(_declared GLOBAL PROPERTY FOLDFREE_DECLARED_MODULES)
  set(${enabledModulesVariable} "")
  foreach(_module IN LISTS FOLDFREE_MODULE_ORDER)
    if(NOT _module IN_LIST _declared OR NOT FOLDFREE_MODULE_${_module})
      continue()
    endif()
    get_property(_depends GLOBAL PROPERTY FOLDFREE_MODULE_${_module}_DEPENDS)
    foreach(_dependency IN LISTS _depends)
      if(NOT _dependency IN_LIST ${enabledModulesVariable})
        message(FATAL_ERROR "FoldFree module ${_module} depends on module ${_dependency}, which is switched off "
                            "or absent: enable -DFOLDFREE_MODULE_${_dependency}=ON or set "
                            "-DFOLDFREE_MODULE_${_module}=OFF")
      endif()
    endforeach()
    get_property(_external GLOBAL PROPERTY FOLDFREE_MODULE_${_module}_EXTERNAL)
    if(BUILD_TESTING)
      get_property(_testExternal GLOBAL PROPERTY FOLDFREE_MODULE_${_module}_TEST_DEPENDS)
      list(APPEND _external ${_testExternal})
    endif()
    foreach(_package IN LISTS _external)
      foldfree_find_external(${_module} ${_package})
    endforeach()
    list(APPEND ${enabledModulesVariable} ${_module})
  endforeach()
endmacro()

# Flags every FoldFree target gets: warnings on, and math that vectorises (no errno from sqrt/log).
function(foldfree_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                             -fno-math-errno -fopenmp-simd)
    if(FOLDFREE_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()

#[[
foldfree_add_gtest_driver(<Module> [NAME <Part>] [NEEDS_DISPLAY] SOURCES <files> [LIBRARIES <targets>])

A GoogleTest driver FoldFree<Module><Part>GTestDriver, every test registered with CTest under the module's label
so that `ctest -L <Module>` runs them. A module whose tests include heavy headers (ITK) splits them into parts, so
that one part is rebuilt without the others.
NEEDS_DISPLAY: the tests render offscreen, which needs an X display here; they run under xvfb-run where it is
installed (Testing/xvfb-run-test.sh, as the driver's emulator, which gtest_discover_tests honours), one at a time
(RESOURCE_LOCK xvfb: two xvfb-run started at once can pick the same server number). (gtest_discover_tests writes property values into its generated file
unquoted, so a test gets one label here; end-to-end tests of the command add their own.)
#]]
function(foldfree_add_gtest_driver module)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NEEDS_DISPLAY" "NAME" "SOURCES;LIBRARIES")
  set(driver FoldFree${module}${arg_NAME}GTestDriver)
  add_executable(${driver} ${arg_SOURCES})
  foldfree_target_defaults(${driver})
  target_link_libraries(${driver} PRIVATE ${arg_LIBRARIES} FoldFree::Testing GTest::gtest GTest::gtest_main)
  if(arg_NEEDS_DISPLAY)
    find_program(FOLDFREE_XVFB_RUN xvfb-run)
    if(FOLDFREE_XVFB_RUN)
      set_target_properties(${driver} PROPERTIES
        CROSSCOMPILING_EMULATOR "bash;${PROJECT_SOURCE_DIR}/Testing/xvfb-run-test.sh")
    endif()
    gtest_discover_tests(${driver} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${module} RESOURCE_LOCK xvfb)
  else()
    gtest_discover_tests(${driver} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${module})
  endif()
endfunction()
