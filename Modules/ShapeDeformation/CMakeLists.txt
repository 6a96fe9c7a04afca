# FoldFreeShapeDeformation: see module.cmake. Eigen, CHOLMOD, and CGAL (header-only) in ffShapeTriangulation.cxx
# only; image IO and resampling live in the applications.
add_library(FoldFreeShapeDeformation
  src/ffJacobianBounds.cxx
  src/ffDiscreteHodgeDecomposition.cxx
  src/ffEdgeReconstruction.cxx
  src/ffFoldoverFreeShapeDeformation.cxx
  src/ffPlanarMeshes.cxx
  src/ffTriangleMeshBackwardMap.cxx
  src/ffPlanarConstraintFile.cxx
  src/ffShapeTriangulation.cxx
  src/ffPoissonCloning.cxx)
add_library(FoldFree::ShapeDeformation ALIAS FoldFreeShapeDeformation)
target_include_directories(FoldFreeShapeDeformation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeShapeDeformation PUBLIC FoldFree::Parameterization PRIVATE SuiteSparse::CHOLMOD CGAL::CGAL)
foldfree_target_defaults(FoldFreeShapeDeformation)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
