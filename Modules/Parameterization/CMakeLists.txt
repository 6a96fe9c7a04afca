# FoldFreeParameterization: see module.cmake. Eigen-only apart from CHOLMOD (through Eigen's CholmodSupport) for the
# harmonic baseline.
add_library(FoldFreeParameterization
  src/ffTriangleMeshTopology.cxx
  src/ffDiskEmbedding.cxx
  src/ffLongestEdgeBisection.cxx
  src/ffStretchMetrics.cxx
  src/ffConstrainedReparameterization.cxx
  src/ffTextureFiles.cxx
  src/ffConstrainedTextureMap.cxx)
add_library(FoldFree::Parameterization ALIAS FoldFreeParameterization)
target_include_directories(FoldFreeParameterization PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeParameterization PUBLIC FoldFree::Core PRIVATE SuiteSparse::CHOLMOD)
foldfree_target_defaults(FoldFreeParameterization)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
