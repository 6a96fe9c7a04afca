# FoldFreeShapeDeformation: see module.cmake. Eigen, CHOLMOD, and CGAL (header-only) in ffShapeTriangulation.cxx
# only; images (ITK) are the separate library FoldFreeShapeDeformationITK, so an Eigen-only user sees no ITK.
add_library(FoldFreeShapeDeformation
  src/ffJacobianBounds.cxx
  src/ffDiscreteHodgeDecomposition.cxx
  src/ffEdgeReconstruction.cxx
  src/ffFoldoverFreeShapeDeformation.cxx
  src/ffPlanarMeshes.cxx
  src/ffTriangleMeshBackwardMap.cxx
  src/ffPlanarConstraintFile.cxx
  src/ffShapeTriangulation.cxx
  src/ffPoissonCloning.cxx
  src/ffPlanarDeformation.cxx)
add_library(FoldFree::ShapeDeformation ALIAS FoldFreeShapeDeformation)
target_include_directories(FoldFreeShapeDeformation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeShapeDeformation PUBLIC FoldFree::Parameterization PRIVATE SuiteSparse::CHOLMOD CGAL::CGAL)
foldfree_target_defaults(FoldFreeShapeDeformation)

# The ITK part: an image as the domain (grid or binary shape), resampled through the deformed mesh, and the
# magnifier of Sec. 5.3. Two translation units include ITK's headers.
add_library(FoldFreeShapeDeformationITK
  src/ffPlanarImageWarp.cxx
  src/ffFoldoverFreeMagnifier.cxx)
add_library(FoldFree::ShapeDeformationITK ALIAS FoldFreeShapeDeformationITK)
target_link_libraries(FoldFreeShapeDeformationITK PUBLIC FoldFree::ShapeDeformation FoldFree::Registration)
foldfree_target_defaults(FoldFreeShapeDeformationITK)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
