# FoldFreeCore: see module.cmake for what the module is. Eigen and TBB only.
add_library(FoldFreeCore
  src/ffRadialKernel.cxx
  src/ffFoldoverFreeDeformationOptions.cxx
  src/ffLandmarkPairTable.cxx
  src/ffAtomicOutputFile.cxx
  src/ffCoreInstantiation2D.cxx
  src/ffCoreInstantiation3D.cxx)
add_library(FoldFree::Core ALIAS FoldFreeCore)
target_include_directories(FoldFreeCore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(FoldFreeCore PUBLIC Eigen3::Eigen TBB::tbb)
foldfree_target_defaults(FoldFreeCore)
# The hot loops are in the explicit instantiations: vectorise them for the build machine's baseline ISA only,
# so the binaries stay portable.
set_source_files_properties(src/ffCoreInstantiation2D.cxx src/ffCoreInstantiation3D.cxx
  PROPERTIES COMPILE_OPTIONS "-O3")

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
