# The hard certified cases take a minute or more on 2 cores.
foldfree_add_gtest_driver(Core
  SLOW "^CellCertificate[.]HardCases|^FoldoverFreeDeformation[.]RandomCases"
  SOURCES
    ffRadialKernelGTest.cxx
    ffSimplePointGTest.cxx
    ffTopologyPreservingRelabelGTest.cxx
    ffRBFInterpolantGTest.cxx
    ffConstraintValidationGTest.cxx
    ffStepLengthGTest.cxx
    ffConstraintReroutingGTest.cxx
    ffCompositeMapGTest.cxx
    ffOneShotDeformationGTest.cxx
    ffFoldoverFreeDeformationGTest.cxx
    ffLandmarkPairTableGTest.cxx
    ffDigitalDiffeomorphismGTest.cxx
    ffCellCertificateGTest.cxx
    ffImageFileChecksGTest.cxx
    ffLandmarkFileIOGTest.cxx
    ffCompositeMapJSONGTest.cxx
    ffReportJSONGTest.cxx
    ffLandmarkGridDemoGTest.cxx
    ffInstructionSetGTest.cxx
  LIBRARIES FoldFree::Core ZLIB::ZLIB)
