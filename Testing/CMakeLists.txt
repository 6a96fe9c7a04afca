# Shared test helpers (libigl's test_common.h, geometry-central's MeshAssetSuite): data lookup, output
# folders, package data through dpkg -L. Paths come in as compile definitions relative to this checkout.
add_library(FoldFreeTesting INTERFACE)
add_library(FoldFree::Testing ALIAS FoldFreeTesting)
target_include_directories(FoldFreeTesting INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The report validator runs under Debian's interpreter, which has python3-jsonschema (a python3 earlier on PATH may not).
find_program(FOLDFREE_TEST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FOLDFREE_TEST_PYTHON)
  find_program(FOLDFREE_TEST_PYTHON python3 REQUIRED)
endif()
target_compile_definitions(FoldFreeTesting INTERFACE
  FOLDFREE_TEST_PYTHON="${FOLDFREE_TEST_PYTHON}"
  FOLDFREE_DATA_DIR="${PROJECT_SOURCE_DIR}/Data"
  FOLDFREE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FOLDFREE_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/Testing/Temporary)

# Formatting is part of the test suite: every C++ source must match .clang-format (clang-format 14).
find_program(FOLDFREE_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(FOLDFREE_CLANG_FORMAT)
  file(GLOB_RECURSE foldfreeFormattedSources CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/Modules/*.h ${PROJECT_SOURCE_DIR}/Modules/*.hxx ${PROJECT_SOURCE_DIR}/Modules/*.cxx
    ${PROJECT_SOURCE_DIR}/Applications/*.h ${PROJECT_SOURCE_DIR}/Applications/*.cxx
    ${PROJECT_SOURCE_DIR}/Testing/*.h ${PROJECT_SOURCE_DIR}/Testing/*.cxx
    ${PROJECT_SOURCE_DIR}/Examples/*.cxx)
  add_test(NAME Style.ClangFormat
    COMMAND ${FOLDFREE_CLANG_FORMAT} --dry-run -Werror ${foldfreeFormattedSources}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Style.ClangFormat PROPERTIES LABELS Style)
else()
  message(STATUS "clang-format not found: the Style.ClangFormat test is not registered")
endif()

# The command line stays thin (issue 19): no Run* function over 80 lines, Applications smaller than Core.
add_test(NAME Style.ThinCommandLine
  COMMAND ${FOLDFREE_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check-thin-commands.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Style.ThinCommandLine PROPERTIES LABELS Style)
