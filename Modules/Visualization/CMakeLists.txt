# FoldFreeVisualization: see module.cmake for what the module is. VTK stays behind the .cxx files (the public
# headers hold Eigen types only), and only the files that need it include it: ffSurfaceIO.cxx (readers, writers) and
# ffVolumeSurface.cxx (flying edges, smoothing), ffSurfaceRendering.cxx (offscreen OpenGL pictures),
# ffTexturedSurfaceRendering.cxx (texture-mapped pictures, texture files) and ffSliceImage.cxx (PNG slices). The .off
# and .ply formats and the surface checks are plain C++.
find_package(X11 REQUIRED)
add_library(FoldFreeVisualization
  src/ffSurfaceTextFiles.cxx
  src/ffPLYFile.cxx
  src/ffSurfaceIO.cxx
  src/ffSurfaceValidation.cxx
  src/ffTrianglePairIntersection.cxx
  src/ffSurfaceChecks.cxx
  src/ffVolumeSurface.cxx
  src/ffSurfaceRendering.cxx
  src/ffTexturedSurfaceRendering.cxx
  src/ffSliceImage.cxx
  src/ffMeshOverlayPNG.cxx
  src/ffFaceValuePictures.cxx
  src/ffIsosurfaceAnalysis.cxx
  src/ffQCReport.cxx
  src/ffVolumeQCReport.cxx
  src/ffMeshQCReport.cxx)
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
    VTK::ImagingCore
    VTK::IOCore
    VTK::IOImage
    VTK::IOPLY
    VTK::IOXML
    VTK::RenderingAnnotation
    VTK::RenderingCore
    VTK::RenderingFreeType
    VTK::RenderingOpenGL2
    X11::X11)
foldfree_target_defaults(FoldFreeVisualization)
# Registers the OpenGL2 and FreeType object factories: without it vtkRenderWindow::New() returns a base object that
# renders nothing. CanRenderOffscreen asks Xlib for the display before any VTK window is made, because VTK's X render
# window aborts the process when it cannot connect.
vtk_module_autoinit(TARGETS FoldFreeVisualization
  MODULES VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::RenderingAnnotation)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
