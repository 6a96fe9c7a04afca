# Benchmarks (DESIGN.md "Measuring"): this project against its peers on the same data, timed in the same run.
# Run them by hand for the figures (README.md); CTest only runs a smoke configuration that checks the promise.
if(NOT TARGET FoldFree::Testing)
  # The data lookup (ffTestingHelpers.h) is part of the test tree.
  message(STATUS "Benchmarks need BUILD_TESTING=ON (FoldFree::Testing): not built")
  return()
endif()

# Colin27 (Debian mricron-data): FoldoverFreeLandmarkWarpImageFilter vs ITK's ThinPlateSplineKernelTransform.
add_executable(ffColin27WarpBenchmark ffColin27WarpBenchmark.cxx)
target_link_libraries(ffColin27WarpBenchmark
  PRIVATE FoldFree::Registration FoldFree::Testing nlohmann_json::nlohmann_json)
foldfree_target_defaults(ffColin27WarpBenchmark)

# smooth12 with ITK's TPS and this project's warp (with the digital-diffeomorphism check): fails when the warp
# folds a voxel by central differences, misses a landmark by more than 1e-3 mm or does not converge; skipped
# (exit 77) when mricron-data is not installed.
add_test(NAME Benchmark.Colin27Smoke COMMAND ffColin27WarpBenchmark --smoke --threads 2)
set_tests_properties(Benchmark.Colin27Smoke PROPERTIES LABELS Benchmark SKIP_RETURN_CODE 77 TIMEOUT 300)
