#!/usr/bin/env bash
# The sanitizer stage of the test command (issue 17), in two build folders beside build/:
# 1. build-sanitizers: the Core and Registration modules (the solver, the landmark and transform file formats, ITK's
#    image side) and their tests, built by g++ under AddressSanitizer and UndefinedBehaviorSanitizer, and run. The
#    tests that take minutes in a release build (the Colin27 warps, the certificate's hard and random cases) are left
#    to the main build: under the sanitizers they would take most of CI's time.
# 2. build-fuzzers: the libFuzzer targets of the parsers (Testing/Fuzz), built by clang (Debian's ITK headers accept
#    only g++, and the parsers do not include them), each run for FOLDFREE_FUZZ_SECONDS (default 20) from its seeds.
# Usage: Testing/Sanitizers/run.sh [BUILD_PREFIX]   (default: the checkout's build-sanitizers and build-fuzzers)
set -euo pipefail
checkout="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
prefix="${1:-${checkout}/build}"
seconds="${FOLDFREE_FUZZ_SECONDS:-20}"
only_core_and_registration=(-DFOLDFREE_MODULE_Visualization=OFF -DFOLDFREE_MODULE_TetMesh=OFF
  -DFOLDFREE_MODULE_Sparse=OFF -DFOLDFREE_MODULE_Parameterization=OFF -DFOLDFREE_MODULE_ShapeDeformation=OFF
  -DFOLDFREE_MODULE_MeshProcessing=OFF -DFOLDFREE_BUILD_APPLICATIONS=OFF -DFOLDFREE_BUILD_BENCHMARKS=OFF)
sanitize="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"

echo "== sanitizers: ${prefix}-sanitizers"
CC=gcc CXX=g++ cmake -S "${checkout}" -B "${prefix}-sanitizers" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="${sanitize}" -DCMAKE_CXX_FLAGS="${sanitize}" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" "${only_core_and_registration[@]}" > /dev/null
cmake --build "${prefix}-sanitizers"
# ITK's and TBB's singletons are not freed at exit, so leak checking is off here; the fuzzers check for leaks.
ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
  ctest --test-dir "${prefix}-sanitizers" --output-on-failure -j2 -E "Colin27|HardCases|RandomCases|FieldEqualsTransformAndReappliesThroughITK|Style"

echo "== fuzzers: ${prefix}-fuzzers, ${seconds} s each"
# The file readers of the mesh and 2-D modules too (VTK, TetGen, CGAL compile under clang); only the fuzz targets and
# what they link are built.
targets="$(sed -n 's/^foldfree_fuzz_target(\([A-Za-z]*\) .*$/\1/p' "${checkout}/Testing/Fuzz/targets.txt")"
CC=clang CXX=clang++ cmake -S "${checkout}" -B "${prefix}-fuzzers" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="${sanitize}" -DCMAKE_CXX_FLAGS="${sanitize} -fsanitize=fuzzer-no-link" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DBUILD_TESTING=OFF -DFOLDFREE_BUILD_FUZZERS=ON -DFOLDFREE_MODULE_Sparse=OFF -DFOLDFREE_MODULE_MeshProcessing=OFF \
  -DFOLDFREE_BUILD_APPLICATIONS=OFF -DFOLDFREE_BUILD_BENCHMARKS=OFF > /dev/null
# shellcheck disable=SC2086
cmake --build "${prefix}-fuzzers" --target ${targets}
while read -r fuzzer seeds; do
  echo "-- ${fuzzer}"
  bash "${checkout}/Testing/Fuzz/run-fuzzer.sh" "${prefix}-fuzzers/bin/${fuzzer}" "${prefix}-fuzzers/Fuzz/${fuzzer}" \
    "${seconds}" ${seeds}
done < <(sed -n 's/^foldfree_fuzz_target(\([A-Za-z]*\) \(.*\))$/\1 \2/p' "${checkout}/Testing/Fuzz/targets.txt" |
  sed "s|@DATA@|${checkout}/Data|g; s|@CORPUS@|${checkout}/Testing/Fuzz/corpus|g")
echo "== sanitizers and fuzzers: no finding"
