foldfree_add_gtest_driver(MeshProcessing
  SOURCES ffSpectralEmbeddingGTest.cxx ffRotationScaleShearGTest.cxx ffMeshSmoothingGTest.cxx ffNormalizedCutPartitionGTest.cxx
    ffPartitionBoundaryRefinementGTest.cxx ffLaplacianDetailTransferGTest.cxx ffPatchResamplingGTest.cxx
    ffSkinSlidingGTest.cxx ffPatchDetailTransferGTest.cxx
  LIBRARIES FoldFree::MeshProcessing)
