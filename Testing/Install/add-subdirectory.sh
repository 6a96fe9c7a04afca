#!/usr/bin/env bash
# Configures (does not build) a project that pulls this checkout in with add_subdirectory and checks what it gets:
# FoldFree's libraries and the command, no test drivers, benchmarks or CPack configuration, and ITK's IO-factory
# registration on FoldFree::Registration without the parent including ITK's use file.
# Usage: add-subdirectory.sh WORK_DIR
set -euo pipefail
work="$1"
checkout="$(cd "$(dirname "$0")/../.." && pwd)"
rm -rf "${work}"
mkdir -p "${work}/parent"
cat > "${work}/parent/CMakeLists.txt" << CMAKE
cmake_minimum_required(VERSION 3.18)
project(Parent LANGUAGES C CXX)
include(CTest)
add_subdirectory("${checkout}" foldfree)
file(WRITE \${CMAKE_BINARY_DIR}/app.cxx "int main() { return 0; }\n")
add_executable(app \${CMAKE_BINARY_DIR}/app.cxx)
target_link_libraries(app PRIVATE FoldFree::Registration)
CMAKE
generator=()
if command -v ninja > /dev/null; then generator=(-G Ninja); fi
cmake -S "${work}/parent" -B "${work}/build" "${generator[@]}" -DFOLDFREE_USE_CCACHE=OFF > "${work}/configure.log" \
  || { cat "${work}/configure.log"; exit 1; }
targets="$(cmake --build "${work}/build" --target help)"
if grep "GTestDriver\|Benchmark" <<< "${targets}" > /dev/null; then
  echo "add_subdirectory pulled in FoldFree's tests or benchmarks:" >&2
  grep "GTestDriver\|Benchmark" <<< "${targets}" >&2
  exit 1
fi
grep "foldfree" <<< "${targets}" > /dev/null || { echo "no foldfree target" >&2; exit 1; }
if [ -f "${work}/build/foldfree/CPackConfig.cmake" ]; then
  echo "add_subdirectory wrote FoldFree's CPack configuration" >&2
  exit 1
fi
# The parent's own target compiles with ITK's factory registration (the generated build files hold its flags).
grep -r "ITK_IO_FACTORY_REGISTER_MANAGER" "${work}/build" --include=build.ninja --include=flags.make -l | head -1 \
  | grep . > /dev/null || { echo "app does not get ITK_IO_FACTORY_REGISTER_MANAGER" >&2; exit 1; }
appFlags="$(grep -A3 "app.cxx.o:" "${work}/build/build.ninja" 2>/dev/null || true)"
if [ -n "${appFlags}" ] && ! grep "ITK_IO_FACTORY_REGISTER_MANAGER" <<< "${appFlags}" > /dev/null; then
  echo "the parent's app does not get ITK_IO_FACTORY_REGISTER_MANAGER from FoldFree::Registration" >&2
  exit 1
fi
echo "add-subdirectory: libraries and command only, ITK IO factories carried by FoldFree::Registration"
