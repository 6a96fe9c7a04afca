#!/usr/bin/env bash
# Builds the Debian packages with cpack, checks their Depends, and (as root, on a machine where the packages are not
# installed yet) installs them with dpkg -i, runs /usr/bin/foldfree, builds the Core example against /usr, and removes
# them again so that the machine is left as it was. Without root it stops after the checks and says so.
# Usage: debian-package.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$(cd "$1" && pwd)"
work="$2"
checkout="$(cd "$(dirname "$0")/../.." && pwd)"
rm -rf "${work}"
mkdir -p "${work}"
(cd "${work}" && cpack --config "${build}/CPackConfig.cmake" -G DEB > cpack.log) || { cat "${work}/cpack.log"; exit 1; }
runtime="$(ls "${work}"/foldfree_*.deb)"
development="$(ls "${work}"/libfoldfree-dev_*.deb)"
for deb in "${runtime}" "${development}"; do
  echo "== $(basename "${deb}")"
  dpkg-deb --field "${deb}" Package Version Architecture Depends
done
# The command links ITK, VTK and TBB dynamically: dpkg-shlibdeps must have found their packages.
runtimeDepends="$(dpkg-deb --field "${runtime}" Depends)"
for package in libtbb libinsighttoolkit5 libvtk9; do
  grep "${package}" <<< "${runtimeDepends}" > /dev/null || { echo "foldfree's Depends lack ${package}" >&2; exit 1; }
done
grep "libinsighttoolkit5-dev" <<< "$(dpkg-deb --field "${development}" Depends)" > /dev/null \
  || { echo "libfoldfree-dev's Depends lack libinsighttoolkit5-dev" >&2; exit 1; }
# (grep -q would close the pipe early and dpkg-deb die of SIGPIPE under pipefail: the listings are read whole.)
runtimeFiles="$(dpkg-deb --contents "${runtime}")"
developmentFiles="$(dpkg-deb --contents "${development}")"
for file in ./usr/bin/foldfree ./usr/share/foldfree/Landmarks/demo-swap-3d.csv; do
  grep "${file}$" <<< "${runtimeFiles}" > /dev/null || { echo "foldfree lacks ${file}" >&2; exit 1; }
done
for file in /FoldFreeConfig.cmake /FoldFreeCoreTargets.cmake /libFoldFreeCore.a /include/FoldFree/ffFoldoverFreeDeformation.h; do
  grep "${file}$" <<< "${developmentFiles}" > /dev/null || { echo "libfoldfree-dev lacks ${file}" >&2; exit 1; }
done

if [ "$(id -u)" -ne 0 ]; then
  echo "debian-package: packages built and checked; not root, so they were not installed (dpkg -i needs root)"
  exit 0
fi
if dpkg-query -W -f='${Status}' foldfree 2>/dev/null | grep -q "install ok installed"; then
  echo "debian-package: a foldfree package is already installed; not replacing it"
  exit 0
fi
cleanup() { dpkg -r libfoldfree-dev foldfree > "${work}/remove.log" 2>&1 || true; }
trap cleanup EXIT
dpkg -i "${runtime}" "${development}"
/usr/bin/foldfree --version
(cd "${work}" && /usr/bin/foldfree demo --quiet)
cmake -S "${checkout}/Examples/CoreLandmarkSolve" -B "${work}/CoreLandmarkSolve" > "${work}/example.log"
cmake --build "${work}/CoreLandmarkSolve" >> "${work}/example.log"
"${work}/CoreLandmarkSolve/foldfree-core-landmark-solve" "${checkout}/Data/Landmarks/colin27-fixed.fcsv" \
  "${checkout}/Data/Landmarks/colin27-moving.fcsv"
echo "debian-package: installed with dpkg -i, /usr/bin/foldfree ran, the Core example built against /usr; removed again"
