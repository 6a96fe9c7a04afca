# FoldFreeTetMesh: see module.cmake. The Eigen-only mesh code, TetGen in ffTetrahedralize.cxx and the .node/.ele
# reader, VTK only for .vtu files; the ITK mesh filter is a header template (include/itk*.h, .hxx).
add_library(FoldFreeTetMesh
  src/ffTetrahedralMesh.cxx
  src/ffTetrahedralize.cxx
  src/ffTetrahedralMeshIO.cxx
  src/ffTetrahedralMeshDeformation.cxx
  src/ffTetrahedralMeshWarp.cxx)
add_library(FoldFree::TetMesh ALIAS FoldFreeTetMesh)
target_include_directories(FoldFreeTetMesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeTetMesh
  PUBLIC FoldFree::Core FoldFree::Visualization
  PRIVATE TetGen::TetGen VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
foldfree_target_defaults(FoldFreeTetMesh)

# The ITK mesh filter: an interface target, so that only the translation units that use it see ITK's headers.
add_library(FoldFreeTetMeshITK INTERFACE)
add_library(FoldFree::TetMeshITK ALIAS FoldFreeTetMeshITK)
target_link_libraries(FoldFreeTetMeshITK INTERFACE FoldFree::TetMesh FoldFree::Registration)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
