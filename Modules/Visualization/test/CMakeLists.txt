# The brute-force comparison in ffSurfaceChecksGTest.cxx calls the library's own triangle-pair predicate, declared in
# the private header src/ffTrianglePairIntersection.h.
foldfree_add_gtest_driver(Visualization
  SOURCES ffSurfaceIOGTest.cxx ffSurfaceChecksGTest.cxx ffVolumeSurfaceGTest.cxx
  LIBRARIES FoldFree::Visualization)
target_include_directories(FoldFreeVisualizationGTestDriver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
