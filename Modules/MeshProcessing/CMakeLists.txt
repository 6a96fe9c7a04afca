# FoldFreeMeshProcessing: see module.cmake. Eigen, CHOLMOD, Spectra and nanoflann (header-only), maxflow; surfaces through Visualization.
add_library(FoldFreeMeshProcessing
  src/ffSpectralEmbedding.cxx
  src/ffRotationScaleShear.cxx
  src/ffMeshSmoothing.cxx
  src/ffNormalizedCutPartition.cxx
  src/ffPartitionBoundaryRefinement.cxx
  src/ffLaplacianDetailTransfer.cxx
  src/ffPatchResampling.cxx
  src/ffPatchDetailTransfer.cxx
  src/ffSkinSliding.cxx
  src/ffMeshPairProcessing.cxx)
add_library(FoldFree::MeshProcessing ALIAS FoldFreeMeshProcessing)
target_include_directories(FoldFreeMeshProcessing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeMeshProcessing
  PUBLIC FoldFree::Parameterization FoldFree::Visualization
  PRIVATE SuiteSparse::CHOLMOD Spectra::Spectra maxflow::maxflow nanoflann::nanoflann)
foldfree_target_defaults(FoldFreeMeshProcessing)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
