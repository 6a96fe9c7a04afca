# Shared test helpers (libigl's test_common.h, geometry-central's MeshAssetSuite): data lookup, output
# folders, package data through dpkg -L. Paths come in as compile definitions relative to this checkout.
add_library(FoldFreeTesting INTERFACE)
add_library(FoldFree::Testing ALIAS FoldFreeTesting)
target_include_directories(FoldFreeTesting INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(FoldFreeTesting INTERFACE
  FOLDFREE_DATA_DIR="${PROJECT_SOURCE_DIR}/Data"
  FOLDFREE_TEST_OUTPUT_DIR="${PROJECT_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/Testing/Temporary)
