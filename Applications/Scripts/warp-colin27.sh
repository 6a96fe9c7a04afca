#!/usr/bin/env bash
# The main job: warp the Colin27 brain (Debian mricron-data) onto the bundled Slicer landmarks, in which two
# landmarks 20 mm apart swap places (ITK's thin-plate spline folds ~6,000 voxels there; FoldFree folds none).
# Pictures of the result (slices with the det J map and the landmarks, the surface coloured by det J) go to
# OUTPUT_DIR/snapshots.
# Usage: warp-colin27.sh [BUILD_DIR [OUTPUT_DIR]]   (defaults: build, BUILD_DIR/colin27-warp)
set -euo pipefail
checkout="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-build}"
output="${2:-${build}/colin27-warp}"
foldfree="${build}/bin/foldfree"
if [[ ! -x "${foldfree}" ]]; then
  echo "warp-colin27.sh: ${foldfree} not found; build first (see README.md)" >&2
  exit 1
fi
colin27="$(dpkg -L mricron-data 2>/dev/null | grep '/ch2.nii.gz$' || true)"
if [[ -z "${colin27}" ]]; then
  echo "warp-colin27.sh: ch2.nii.gz not found; install the Debian package mricron-data" >&2
  exit 1
fi
mkdir -p "${output}/snapshots"
# The pictures need an X display; on a server (no DISPLAY) the command runs under xvfb-run, which the install script
# installs.
launcher=()
if [[ -z "${DISPLAY:-}" ]] && command -v xvfb-run >/dev/null; then
  launcher=(xvfb-run -a -s "-screen 0 1280x1024x24 -nolisten tcp")
fi
# transform.h5 is the exact map as an ITK transform file (itk::FoldoverFreeRBFTransform; foldfree transform-points and
# jacobian read it); displacement-transform.h5 the field as an itk::DisplacementFieldTransform, which 3D Slicer and
# antsApplyTransforms load as they are.
# report.html is the page to look at first (open it in any browser): the verdict, the figures of report.json, slices
# through every landmark before and after (flicker), det J in colour, the det J histogram and a 3-D view.
# --force: this folder belongs to the script; re-running replaces its own earlier results.
# --kernel gaussian:30: on this swap the written 1 mm field passes the strict finite-difference test with it (0 of
# 7.1 M voxels); the default biharmonic kernel has a cone point at every landmark, where 79 voxels fail it even with
# every voxel checked (Documentation/Registration.md), and warp then exits non-zero.
"${launcher[@]}" "${foldfree}" warp \
  --moving "${colin27}" \
  --fixed-landmarks "${checkout}/Data/Landmarks/colin27-fixed.fcsv" \
  --moving-landmarks "${checkout}/Data/Landmarks/colin27-moving.fcsv" \
  --kernel gaussian:30 \
  --output "${output}/colin27-warped.nii.gz" \
  --displacement-field "${output}/displacement-field.nii.gz" \
  --jacobian "${output}/jacobian-determinant.nii.gz" \
  --transform "${output}/transform.h5" \
  --displacement-transform "${output}/displacement-transform.h5" \
  --report "${output}/report.json" \
  --qc-report "${output}/report.html" \
  --snapshots "${output}/snapshots" \
  --force
echo "outputs in ${output}/"
