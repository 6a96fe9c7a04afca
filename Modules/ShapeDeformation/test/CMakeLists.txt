foldfree_add_gtest_driver(ShapeDeformation
  SOURCES ffJacobianBoundsGTest.cxx ffDiscreteHodgeDecompositionGTest.cxx ffShapeDeformationGTest.cxx ffPlanarMeshesGTest.cxx ffPoissonCloningGTest.cxx ffPlanarDeformationGTest.cxx
  LIBRARIES FoldFree::ShapeDeformation)
# The ITK part: images deformed through a mesh, binary shapes, the magnifier.
foldfree_add_gtest_driver(ShapeDeformation NAME ITK
  SOURCES ffFoldoverFreeMagnifierGTest.cxx
  LIBRARIES FoldFree::ShapeDeformationITK)
