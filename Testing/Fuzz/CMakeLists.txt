# libFuzzer targets for the parsers (issue 17): -DFOLDFREE_BUILD_FUZZERS=ON with clang. Testing/Sanitizers/run.sh
# builds and runs them (targets.txt lists them with their seeds); a finding leaves the input in
# <build>/Fuzz/<target>/artifacts.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FOLDFREE_BUILD_FUZZERS needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
function(foldfree_add_fuzzer name)
  add_executable(${name} ${name}.cxx)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

foldfree_add_fuzzer(ffFuzzLandmarkPairTable FoldFree::Core)
foldfree_add_fuzzer(ffFuzzImageFileChecks FoldFree::Core)
# The landmark, JSON transform and FixedParameters parsers are Core's (ITK-free): Debian's ITK headers accept GCC only
# ("Unsupported compiler" under clang), so no fuzz target may link an ITK translation unit.
foldfree_add_fuzzer(ffFuzzLandmarkSet FoldFree::Core)
foldfree_add_fuzzer(ffFuzzTransformFile FoldFree::Core)
foldfree_add_fuzzer(ffFuzzCompositeMapParameters FoldFree::Core)
if(FOLDFREE_MODULE_Visualization)
  foldfree_add_fuzzer(ffFuzzSurfaceFile FoldFree::Visualization)
endif()
if(FOLDFREE_MODULE_TetMesh)
  foldfree_add_fuzzer(ffFuzzTetGenFiles FoldFree::TetMesh)
endif()
if(FOLDFREE_MODULE_ShapeDeformation)
  foldfree_add_fuzzer(ffFuzzConstraintFiles FoldFree::ShapeDeformation FoldFree::Parameterization)
endif()
