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
set_tests_properties(Benchmark.Colin27Smoke PROPERTIES LABELS "Benchmark;slow" SKIP_RETURN_CODE 77 TIMEOUT 300)

# det J of one field five ways (issue 18): ITK's DisplacementFieldJacobianDeterminantFilter as is (direction ignored,
# what plastimatch jacobian reports), the same filter on the field in the grid's axes and on an identity-direction
# grid, DisplacementFieldJacobianAnalysis and hand-written central differences. Default field: FoldFree's Colin27
# swap warp with gaussian:30, computed in process.
add_executable(ffDirectionConventionBenchmark ffDirectionConventionBenchmark.cxx)
target_link_libraries(ffDirectionConventionBenchmark
  PRIVATE FoldFree::Registration FoldFree::Testing nlohmann_json::nlohmann_json)
foldfree_target_defaults(ffDirectionConventionBenchmark)

# The Colin27 warp and the five det J images (about 20 s on 2 cores): fails unless the direction-correct opinions
# agree and FoldFree's field folds no voxel; skipped (exit 77) when mricron-data is not installed.
add_test(NAME Benchmark.DirectionConventionSmoke COMMAND ffDirectionConventionBenchmark --threads 2)
set_tests_properties(Benchmark.DirectionConventionSmoke PROPERTIES LABELS "Benchmark;slow" SKIP_RETURN_CODE 77 TIMEOUT 300)

# A thin spherical shell as an OpenVDB level set: the sparse warp against the dense filter and ITK's TPS on the same
# shell as an image, each run in its own process for its peak memory.
if(FOLDFREE_MODULE_Sparse)
  add_executable(ffSparseShellWarpBenchmark ffSparseShellWarpBenchmark.cxx)
  target_link_libraries(ffSparseShellWarpBenchmark
    PRIVATE FoldFree::Sparse FoldFree::Registration nlohmann_json::nlohmann_json)
  foldfree_target_defaults(ffSparseShellWarpBenchmark)
  # Side 96: fails unless the sparse warp is fold-free, its region closed, converged, and solved on fewer voxels
  # than the dense warp of the same box.
  add_test(NAME Benchmark.SparseShellSmoke COMMAND ffSparseShellWarpBenchmark --smoke --threads 2)
  set_tests_properties(Benchmark.SparseShellSmoke PROPERTIES LABELS "Benchmark;slow" TIMEOUT 300)
endif()

# A streamed warp of a synthetic N^3 uint8 volume (default 1024^3) through stock ITK: peak memory and time, FoldFree's
# transform against ITK's thin-plate spline (README.md). The smoke run (64^3, 8 pieces) fails unless the streamed file
# equals one unstreamed resampling and the solve converged.
add_executable(ffStreamingWarpBenchmark ffStreamingWarpBenchmark.cxx)
target_link_libraries(ffStreamingWarpBenchmark PRIVATE FoldFree::Registration nlohmann_json::nlohmann_json)
foldfree_target_defaults(ffStreamingWarpBenchmark)
add_test(NAME Benchmark.StreamingWarpSmoke COMMAND ffStreamingWarpBenchmark --smoke --threads 2)
set_tests_properties(Benchmark.StreamingWarpSmoke PROPERTIES LABELS "Benchmark;slow" TIMEOUT 300)
