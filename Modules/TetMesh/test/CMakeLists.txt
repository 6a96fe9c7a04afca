# The Eigen / TetGen / VTK part of the module in one driver; the ITK mesh filter in its own (ITK's headers compile
# slowly). The real meshes (femur.off, hand.off) come from Debian libcgal-demo's data.tar.gz; the tests that need
# them skip, naming the package, when it is not installed.
foldfree_add_gtest_driver(TetMesh
  SOURCES
    ffTetMeshTestSurfacesGTest.cxx
    ffTetrahedralMeshGTest.cxx
    ffTetrahedralizeGTest.cxx
    ffTetrahedralMeshIOGTest.cxx
    ffTetrahedralMeshDeformationGTest.cxx
    ffTetrahedralMeshWarpGTest.cxx
  LIBRARIES FoldFree::TetMesh)
foldfree_add_gtest_driver(TetMesh NAME ITK
  SOURCES itkFoldoverFreeLandmarkWarpMeshFilterGTest.cxx
  LIBRARIES FoldFree::TetMeshITK)
