#!/usr/bin/env bash
# Issue 10: a soft-float target must not be slower for the core than a hard-float one (the core
# uses no float). Counts one sampling step (step_cost.cpp at the default window) in the
# hard-float image and in the soft-float one, and fails when the soft-float step executes more
# than 16 instructions more (the code differs only in the ABI's register use around calls).
# scripts/ci/cross.sh runs it on the Cortex-M4F and M3 presets' images after their suites.
# usage: check_soft_not_slower.sh HARD_MACHINE HARD_IMAGE SOFT_MACHINE SOFT_IMAGE
set -euo pipefail
here=$(dirname "$0")
hard=$("$here/count_instructions.sh" "$1" "" "$2") || exit $?
soft=$("$here/count_instructions.sh" "$3" "" "$4") || exit $?
echo "step: hard float $hard instructions ($(basename "$2"), $1), soft float $soft ($(basename "$4"), $3)"
if [ "$soft" -gt $((hard + 16)) ]; then
  echo "check_soft_not_slower.sh: FAILED: the soft-float step is $((soft - hard)) instructions slower" >&2
  exit 1
fi
echo "check_soft_not_slower.sh: the soft-float step is not slower (within 16 instructions)"
