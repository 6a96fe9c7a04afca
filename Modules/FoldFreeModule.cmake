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

include(${CMAKE_CURRENT_LIST_DIR}/FoldFreeFindExternal.cmake)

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
foldfree_add_gtest_driver(<Module> [NAME <Part>] [NEEDS_DISPLAY] [SLOW <regex>] SOURCES <files> [LIBRARIES <targets>])

A GoogleTest driver FoldFree<Module><Part>GTestDriver, every test registered with CTest under the module's label
so that `ctest -L <Module>` runs them. A module whose tests include heavy headers (ITK) splits them into parts, so
that one part is rebuilt without the others.
SLOW: a regular expression; the tests whose names match it also get the label `slow` (`ctest -LE slow` leaves them out).
NEEDS_DISPLAY: the tests render offscreen, which needs an X display here; they run under xvfb-run where it is
installed (Testing/xvfb-run-test.sh, as the driver's emulator, which gtest_discover_tests honours), one at a time
(RESOURCE_LOCK xvfb: two xvfb-run started at once can pick the same server number). (gtest_discover_tests writes property values into its generated file
unquoted, so a test gets one label here; end-to-end tests of the command add their own.)
#]]
function(foldfree_add_gtest_driver module)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NEEDS_DISPLAY" "NAME;SLOW" "SOURCES;LIBRARIES")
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
  if(arg_SLOW)
    # The tests whose names match SLOW (a regular expression) get the label `slow` too, so that `ctest -LE slow` is a
    # quick loop. The discovered tests exist only when CTest reads the driver's generated file, so the labels are set
    # by a file CTest includes after it.
    set(labelFile ${CMAKE_CURRENT_BINARY_DIR}/${driver}_slow_labels.cmake)
    set(template [=[
foreach(_foldfreeTest IN LISTS @DRIVER@_TESTS)
  if(_foldfreeTest MATCHES "@PATTERN@")
    set_tests_properties("${_foldfreeTest}" PROPERTIES LABELS "@MODULE@;slow")
  endif()
endforeach()
]=])
    string(REPLACE "@DRIVER@" "${driver}" template "${template}")
    string(REPLACE "@PATTERN@" "${arg_SLOW}" template "${template}")
    string(REPLACE "@MODULE@" "${module}" template "${template}")
    file(GENERATE OUTPUT ${labelFile} CONTENT "${template}")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labelFile})
  endif()
endfunction()

#[[
foldfree_install_module(<Name>)

Installs the module's libraries (every FoldFree* library target its folder defines) into the export set
FoldFree<Name>Targets (imported as FoldFree::<Target without the FoldFree prefix>, e.g. FoldFree::Registration), and
its headers under include/FoldFree. The include directories of the build tree become $<BUILD_INTERFACE:...> and the
installed tree's $<INSTALL_INTERFACE:include/FoldFree>, so the exported targets carry no path of this checkout.
Called by the top-level CMakeLists.txt after the module's add_subdirectory.
#]]
function(foldfree_install_module name)
  set(folder ${PROJECT_SOURCE_DIR}/Modules/${name})
  get_property(targets DIRECTORY ${folder} PROPERTY BUILDSYSTEM_TARGETS)
  set(libraries "")
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(target MATCHES "^FoldFree" AND type MATCHES "LIBRARY$")
      list(APPEND libraries ${target})
      get_target_property(includes ${target} INTERFACE_INCLUDE_DIRECTORIES)
      if(includes)
        set(rewritten "")
        foreach(directory IN LISTS includes)
          if(directory MATCHES "^\\$<" OR NOT IS_ABSOLUTE "${directory}")
            list(APPEND rewritten "${directory}")
          else()
            list(APPEND rewritten "$<BUILD_INTERFACE:${directory}>")
          endif()
        endforeach()
        list(APPEND rewritten "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/FoldFree>")
        set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${rewritten}")
      endif()
      string(REGEX REPLACE "^FoldFree" "" exportName ${target})
      set_target_properties(${target} PROPERTIES EXPORT_NAME ${exportName})
    endif()
  endforeach()
  install(TARGETS ${libraries} EXPORT FoldFree${name}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Runtime NAMELINK_COMPONENT Development
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
  install(EXPORT FoldFree${name}Targets NAMESPACE FoldFree:: DESTINATION ${FOLDFREE_INSTALL_CMAKEDIR}
    COMPONENT Development)
  if(EXISTS ${folder}/include)
    install(DIRECTORY ${folder}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/FoldFree COMPONENT Development)
  endif()
  get_property(depends GLOBAL PROPERTY FOLDFREE_MODULE_${name}_DEPENDS)
  get_property(external GLOBAL PROPERTY FOLDFREE_MODULE_${name}_EXTERNAL)
  set_property(GLOBAL APPEND_STRING PROPERTY FOLDFREE_INSTALLED_MODULE_TABLE
    "set(FoldFree_${name}_DEPENDS \"${depends}\")\nset(FoldFree_${name}_EXTERNAL \"${external}\")\n")
endfunction()
