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
if(FOLDFREE_MODULE_Registration)
  foldfree_add_fuzzer(ffFuzzLandmarkSet FoldFree::Registration)
  foldfree_add_fuzzer(ffFuzzTransformFile FoldFree::Registration)
endif()
