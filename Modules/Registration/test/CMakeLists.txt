# Split into drivers so that each part relinks alone; the files without ITK compile in seconds.
foldfree_add_gtest_driver(Registration NAME JacobianAnalysis
  SOURCES itkDisplacementFieldJacobianAnalysisGTest.cxx
  LIBRARIES FoldFree::Registration)
foldfree_add_gtest_driver(Registration NAME Transform
  SOURCES itkFoldoverFreeRBFTransformGTest.cxx
  LIBRARIES FoldFree::Registration)
# The filter on the real Colin27 volume and AAL atlas (Debian mricron-data).
foldfree_add_gtest_driver(Registration NAME Colin27
  SOURCES itkFoldoverFreeLandmarkWarpImageFilterGTest.cxx
  LIBRARIES FoldFree::Registration)
# ITK transform files, streaming through stock filters, work units (a small synthetic image).
foldfree_add_gtest_driver(Registration NAME TransformIO
  SOURCES itkFoldoverFreeTransformIOGTest.cxx
  LIBRARIES FoldFree::Registration)
