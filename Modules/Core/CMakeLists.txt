# FoldFreeCore: see module.cmake for what the module is. Eigen, TBB and nlohmann-json (landmark and transform
# files, the report schema's pieces), and zlib for the checks of image files'
# bytes (ffImageFileChecks.cxx: a .nii.gz file's bytes are counted, as ITK reads a truncated one without a word).
find_package(ZLIB REQUIRED)
add_library(FoldFreeCore
  src/ffRadialKernel.cxx
  src/ffRadialTermsKernel.cxx
  src/ffFoldoverFreeDeformationOptions.cxx
  src/ffLandmarkPairTable.cxx
  src/ffAtomicOutputFile.cxx
  src/ffTemporaryFiles.cxx
  src/ffImageFileChecks.cxx
  src/ffLandmarkFileIO.cxx
  src/ffCompositeMapJSON.cxx
  src/ffCompositeMapParameters.cxx
  src/ffDigitalDiffeomorphism.cxx
  src/ffLandmarkGridDemo.cxx
  src/ffCoreInstantiation2D.cxx
  src/ffCoreInstantiation3D.cxx)
add_library(FoldFree::Core ALIAS FoldFreeCore)
target_include_directories(FoldFreeCore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeCore PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)
foldfree_target_defaults(FoldFreeCore)
# The N * m loop: compiled for AVX-512, AVX2 and the baseline, chosen at load time (see the file).
set_source_files_properties(src/ffRadialTermsKernel.cxx PROPERTIES COMPILE_OPTIONS "-O3")

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
