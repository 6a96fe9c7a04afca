# Split into drivers so that each part relinks alone; the files without ITK compile in seconds.
foldfree_add_gtest_driver(Registration NAME JacobianAnalysis
  SOURCES itkDisplacementFieldJacobianAnalysisGTest.cxx
  LIBRARIES FoldFree::Registration)
foldfree_add_gtest_driver(Registration NAME Transform
  SOURCES itkFoldoverFreeRBFTransformGTest.cxx
  LIBRARIES FoldFree::Registration)
# The filter on the real Colin27 volume and AAL atlas (Debian mricron-data). Its fixture warps the 7 M-voxel volume
# once in SetUpTestSuite; discovered, each TEST would run in a process of its own and warp it again (51 s against 21 s
# in one process), so the driver runs whole as one test, labelled slow (ctest -LE slow skips it).
add_executable(FoldFreeRegistrationColin27GTestDriver itkFoldoverFreeLandmarkWarpImageFilterGTest.cxx)
foldfree_target_defaults(FoldFreeRegistrationColin27GTestDriver)
target_link_libraries(FoldFreeRegistrationColin27GTestDriver
  PRIVATE FoldFree::Registration FoldFree::Testing GTest::gtest GTest::gtest_main)
add_test(NAME Registration.Colin27 COMMAND FoldFreeRegistrationColin27GTestDriver)
set_tests_properties(Registration.Colin27 PROPERTIES LABELS "Registration;slow" TIMEOUT 600)
# ITK transform files, streaming through stock filters, work units, WarpImageWithLandmarks (a small synthetic image).
foldfree_add_gtest_driver(Registration NAME TransformIO
  SOURCES itkFoldoverFreeTransformIOGTest.cxx ffLandmarkImageWarpGTest.cxx
  LIBRARIES FoldFree::Registration nlohmann_json::nlohmann_json)
