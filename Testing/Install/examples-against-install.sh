#!/usr/bin/env bash
# Installs the build tree into a fresh prefix and builds and runs every project under Examples/ against it, as an
# outside user would: each is configured with nothing but -DCMAKE_PREFIX_PATH=<prefix>.
# Usage: examples-against-install.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$1"
work="$2"
checkout="$(cd "$(dirname "$0")/../.." && pwd)"
rm -rf "${work}"
mkdir -p "${work}"
prefix="${work}/prefix"
cmake --install "${build}" --prefix "${prefix}" > "${work}/install.log"
test -f "${prefix}/lib/cmake/FoldFree/FoldFreeConfig.cmake" || {
  # GNUInstallDirs may put the libraries under lib/<multiarch>
  find "${prefix}" -name FoldFreeConfig.cmake | grep -q . || { echo "no FoldFreeConfig.cmake installed" >&2; exit 1; }
}
test -x "${prefix}/bin/foldfree"
"${prefix}/bin/foldfree" --version
# The installed command finds its bundled data next to itself, not in this checkout.
(cd "${work}" && "${prefix}/bin/foldfree" demo --quiet --report "${work}/demo-report.json")

colin27="$(dpkg -L mricron-data 2>/dev/null | grep '/ch2.nii.gz$' || true)"
aal="$(dpkg -L mricron-data 2>/dev/null | grep '/aal.nii.gz$' || true)"
if [ -z "${colin27}" ] || [ -z "${aal}" ]; then
  echo "examples-against-install: ch2.nii.gz/aal.nii.gz not found; install the Debian package mricron-data" >&2
  exit 1
fi
generator=()
if command -v ninja > /dev/null; then generator=(-G Ninja); fi
for example in CoreLandmarkSolve ITKLandmarkWarp VTKLabelSurface; do
  echo "== ${example}"
  cmake -S "${checkout}/Examples/${example}" -B "${work}/${example}" "${generator[@]}" \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="${prefix}" > "${work}/${example}-configure.log" \
    || { cat "${work}/${example}-configure.log"; exit 1; }
  cmake --build "${work}/${example}" > "${work}/${example}-build.log" || { cat "${work}/${example}-build.log"; exit 1; }
done
landmarks="${checkout}/Data/Landmarks"
"${work}/CoreLandmarkSolve/foldfree-core-landmark-solve" "${landmarks}/colin27-fixed.fcsv" "${landmarks}/colin27-moving.fcsv"
"${work}/ITKLandmarkWarp/foldfree-itk-landmark-warp" "${colin27}" "${landmarks}/colin27-fixed.fcsv" \
  "${landmarks}/colin27-moving.fcsv" "${work}/colin27-warped.nii.gz"
"${work}/ITKLandmarkWarp/foldfree-itk-landmark-warp" "${aal}" "${landmarks}/colin27-fixed.fcsv" \
  "${landmarks}/colin27-moving.fcsv" "${work}/aal-warped.nii.gz" nearest
# AAL label 1 (Precentral_L, code 2001 in aal.nii.txt) after the warp, inspected with VTK.
"${work}/VTKLabelSurface/foldfree-vtk-label-surface" "${work}/aal-warped.nii.gz" 1 "${work}/precentral-left.vtp"
echo "examples-against-install: every example built against ${prefix} and ran"
