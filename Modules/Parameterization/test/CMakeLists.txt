foldfree_add_gtest_driver(Parameterization
  SOURCES ffParameterizationGTest.cxx
  LIBRARIES FoldFree::Parameterization)
