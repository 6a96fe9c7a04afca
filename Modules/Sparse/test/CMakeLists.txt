foldfree_add_gtest_driver(Sparse
  SOURCES itkVDBGridConversionGTest.cxx
  LIBRARIES FoldFree::Sparse)
