#!/usr/bin/env bash
# Installs every Debian 12 package FoldFree's build, tests and test data need; skips what is installed.
# Idempotent: a second run installs nothing and does not touch apt's lists.
# Usage: bash Applications/Scripts/install-dependencies.sh   (as root, or with sudo available)
set -euo pipefail

packages=(
  # toolchain
  cmake ninja-build g++ ccache pkg-config clang-format python3
  # the report schema's validator in the tests (Testing/validate-report.py); dpkg-dev for cpack -G DEB's dependency scan
  python3-jsonschema dpkg-dev file
  # Core and the command line
  libeigen3-dev libtbb-dev libcli11-dev nlohmann-json3-dev zlib1g-dev
  # tests and benchmarks; clang with its sanitizer and libFuzzer runtimes for the sanitizer stage (Testing/Sanitizers)
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
  # Registration (ITK 5.2; FFTW and the GDCM tools keep ITK's CMake configuration quiet and complete)
  libinsighttoolkit5-dev libfftw3-dev libgdcm-tools
  # Visualization (VTK 9.1) and headless rendering; Chromium opens the --qc-report pages in the tests
  # (Testing/QCReport/check-qc-report.py: --headless --dump-dom and --screenshot)
  libvtk9-dev xvfb xauth chromium
  # TetMesh, Sparse (OpenVDB's CMake module needs Boost.Iostreams, which libopenvdb-dev does not pull in)
  libtet1.5-dev libopenvdb-dev libboost-iostreams-dev
  # Parameterization, ShapeDeformation, MeshProcessing helpers
  libsuitesparse-dev libcgal-dev libspectra-dev libmaxflow-dev libnanoflann-dev
  # real test data: Colin27 + AAL atlas, ITK example images, CGAL's meshes
  mricron-data insighttoolkit5-examples libcgal-demo
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-dependencies: all ${#packages[@]} packages are installed"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install-dependencies: missing packages ${missing[*]}; run this script as root or install sudo" >&2
  exit 1
fi

echo "install-dependencies: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -q
"${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
