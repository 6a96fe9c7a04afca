# FoldFreeCore: see module.cmake for what the module is. Eigen, TBB and nlohmann-json (landmark and transform
# files, the report schema's pieces), and zlib for the checks of image files'
# bytes (ffImageFileChecks.cxx: a .nii.gz file's bytes are counted, as ITK reads a truncated one without a word).
find_package(ZLIB REQUIRED)
add_library(FoldFreeCore
  src/ffRadialKernel.cxx
  src/ffRadialTermsKernel.cxx
  src/ffInstructionSet.cxx
  src/ffFoldoverFreeDeformationOptions.cxx
  src/ffLandmarkPairTable.cxx
  src/ffAtomicOutputFile.cxx
  src/ffTemporaryFiles.cxx
  src/ffImageFileChecks.cxx
  src/ffLandmarkFileIO.cxx
  src/ffCompositeMapJSON.cxx
  src/ffCompositeMapParameters.cxx
  src/ffDigitalDiffeomorphism.cxx
  src/ffSimplePoint.cxx
  src/ffTopologyPreservingRelabel.cxx
  src/ffLandmarkGridDemo.cxx
  src/ffCoreInstantiation2D.cxx
  src/ffCoreInstantiation3D.cxx)
add_library(FoldFree::Core ALIAS FoldFreeCore)
target_include_directories(FoldFreeCore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeCore PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)
foldfree_target_defaults(FoldFreeCore)
# The N * m loop: compiled for AVX-512, AVX2 and the baseline, one chosen per call (ffInstructionSet.h). Without
# -fno-trapping-math GCC keeps a select over an arithmetic result scalar on the paths without AVX-512's masks (the
# operation "might trap"); nothing here enables floating-point traps. libmvec (glibc) holds the vector exp and log.
set_source_files_properties(src/ffRadialTermsKernel.cxx PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_link_libraries(FoldFreeCore PRIVATE mvec)
endif()

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
