#!/usr/bin/env bash
# The same demo on every instruction-set path this CPU runs (FOLDFREE_INSTRUCTION_SET): the same iterations, min det J
# to 3 digits and folds; and an unknown or unrunnable name is refused with exit code 2 before any work.
# Usage: check-instruction-sets.sh FOLDFREE_EXECUTABLE
set -euo pipefail
foldfree="$1"
sets="$("${foldfree}" --extended-version | sed -n 's/^  instruction sets: \(.*\); active.*/\1/p' | tr -d ',')"
if [[ -z "${sets}" ]]; then
  echo "no 'instruction sets:' line in foldfree --extended-version" >&2
  exit 1
fi
reference=""
for set in ${sets}; do
  figures="$(FOLDFREE_INSTRUCTION_SET="${set}" "${foldfree}" demo --quiet |
    grep -o -E 'converged after [0-9]+ iterations|min det J [0-9.e+-]+|[0-9]+ folded' | tr '\n' ' ')"
  echo "${set}: ${figures}"
  if [[ -z "${reference}" ]]; then
    reference="${figures}"
  elif [[ "${figures}" != "${reference}" ]]; then
    echo "FAIL: ${set} differs from the baseline: '${figures}' != '${reference}'" >&2
    exit 1
  fi
done
for bad in avx1024 x86-64-v9; do
  status=0
  message="$(FOLDFREE_INSTRUCTION_SET="${bad}" "${foldfree}" demo --quiet 2>&1)" || status=$?
  if [[ ${status} -ne 2 || "${message}" != *"FOLDFREE_INSTRUCTION_SET"*"'${bad}'"* ]]; then
    echo "FAIL: FOLDFREE_INSTRUCTION_SET=${bad}: exit ${status}, '${message}'" >&2
    exit 1
  fi
done
# A set the CPU cannot run (x86-64-v4 on an AVX2 machine) is refused naming what it runs.
for set in x86-64-v3 x86-64-v4; do
  if [[ " ${sets} " != *" ${set} "* ]]; then
    status=0
    message="$(FOLDFREE_INSTRUCTION_SET="${set}" "${foldfree}" demo --quiet 2>&1)" || status=$?
    if [[ ${status} -ne 2 || "${message}" != *"no such path"* ]]; then
      echo "FAIL: FOLDFREE_INSTRUCTION_SET=${set} on a CPU without it: exit ${status}, '${message}'" >&2
      exit 1
    fi
  fi
done
echo "every path agrees: ${sets}"
