# FoldFreeVisualization: see module.cmake for what the module is. VTK stays behind the .cxx files (the public
# headers hold Eigen types only), and only the files that need it include it: ffSurfaceIO.cxx (readers, writers) and
# ffVolumeSurface.cxx (flying edges, smoothing). The .off format and the surface checks are plain C++.
add_library(FoldFreeVisualization
  src/ffSurfaceTextFiles.cxx
  src/ffSurfaceIO.cxx
  src/ffSurfaceValidation.cxx
  src/ffTrianglePairIntersection.cxx
  src/ffSurfaceChecks.cxx
  src/ffVolumeSurface.cxx)
add_library(FoldFree::Visualization ALIAS FoldFreeVisualization)
target_include_directories(FoldFreeVisualization PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeVisualization
  PUBLIC FoldFree::Core
  PRIVATE
    VTK::CommonCore
    VTK::CommonDataModel
    VTK::CommonExecutionModel
    VTK::FiltersCore
    VTK::IOGeometry
    VTK::IOPLY
    VTK::IOXML)
foldfree_target_defaults(FoldFreeVisualization)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
