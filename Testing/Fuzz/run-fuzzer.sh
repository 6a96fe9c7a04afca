#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time, from its seed folders, in a fresh work folder; prints libFuzzer's final
# statistics (executions, coverage). A crash, a sanitizer report, a leak, a timeout or an uncaught exception fails it.
# Usage: run-fuzzer.sh FUZZER WORK_FOLDER SECONDS SEED_FOLDER...
set -euo pipefail
here="$(dirname "$(realpath "${BASH_SOURCE[0]}")")"
fuzzer="$(realpath "$1")"
work="$(realpath -m "$2")"
seconds="$3"
shift 3
seeds=()
for seed in "$@"; do
  seeds+=("$(realpath "${seed}")")
done
rm -rf "${work}"
mkdir -p "${work}/corpus" "${work}/artifacts"
cd "${work}"
status=0
LSAN_OPTIONS="suppressions=${here}/lsan-suppressions.txt${LSAN_OPTIONS:+:${LSAN_OPTIONS}}" \
  "${fuzzer}" -max_total_time="${seconds}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="${work}/artifacts/" "${work}/corpus" "${seeds[@]}" > "${work}/log.txt" 2>&1 || status=$?
grep -E "^(#[0-9]+[[:space:]]+DONE|stat::|Done )|ERROR|SUMMARY|deadly|crash-|timeout-|leak-" "${work}/log.txt" | tail -25 || true
if [[ ${status} -ne 0 ]]; then
  tail -60 "${work}/log.txt"
  echo "run-fuzzer.sh: $(basename "${fuzzer}") found a problem (exit ${status}); the input is in ${work}/artifacts" >&2
fi
exit "${status}"
