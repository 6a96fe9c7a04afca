foldfree_add_gtest_driver(Sparse
  SOURCES itkVDBGridConversionGTest.cxx ffSparseGridWarpGTest.cxx ffBrainLevelSetWarpGTest.cxx
  LIBRARIES FoldFree::Sparse)
