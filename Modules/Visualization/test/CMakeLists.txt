# The brute-force comparison in ffSurfaceChecksGTest.cxx calls the library's own triangle-pair predicate, declared in
# the private header src/ffTrianglePairIntersection.h.
foldfree_add_gtest_driver(Visualization
  SOURCES ffSurfaceIOGTest.cxx ffSurfaceChecksGTest.cxx ffVolumeSurfaceGTest.cxx ffIsosurfaceAnalysisGTest.cxx
          ffQCReportGTest.cxx
  LIBRARIES FoldFree::Visualization VTK::IOImage VTK::CommonDataModel)
target_include_directories(FoldFreeVisualizationGTestDriver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)

# The rendering tests need an X server for the offscreen OpenGL window: they run under `xvfb-run -a` where it is
# installed, and skip naming the reason CanRenderOffscreen gives where no display can be made.
foldfree_add_gtest_driver(Visualization NAME Rendering NEEDS_DISPLAY
  SOURCES ffSurfaceRenderingGTest.cxx ffTexturedSurfaceRenderingGTest.cxx
  LIBRARIES FoldFree::Visualization VTK::IOImage VTK::CommonDataModel)

# Fig. 4-5 on the AAL atlas's Precentral_L (Debian mricron-data): ITK's thin-plate spline against the foldover-free
# warp, on the label map and on the surface's vertices.
if(FOLDFREE_MODULE_Registration)
  foldfree_add_gtest_driver(Visualization NAME Precentral SLOW "^PrecentralFold[.]"
    SOURCES ffPrecentralFoldGTest.cxx
    LIBRARIES FoldFree::Visualization FoldFree::Registration)
endif()
