#!/usr/bin/env bash
# The step-cost gate (ctest bench_step_instructions, tests/bench/target/CMakeLists.txt): counts
# the instructions of one SpeedTask::step in each image (step_cost.cpp at windows 1, 18, 128)
# and fails when any count exceeds BUDGET, or when the step grows with the window: no image may
# cost more than the first (the smallest window) by more than 32 instructions (a pass over the
# window's entries adds at least 3 per entry, 381 at window 128). Counts may fall with the
# window: on the Cortex-M0 the software divide's time depends on its operands.
# usage: check_step_cost.sh BUDGET MACHINE "QEMU OPTIONS" IMAGE...   (images by increasing window)
set -euo pipefail
budget=$1 machine=$2 options=$3
shift 3
here=$(dirname "$0")
fail=0 first='' lo='' hi='' slack=32
for image in "$@"; do
  n=$("$here/count_instructions.sh" "$machine" "$options" "$image") || exit $?
  verdict=ok
  if [ "$n" -gt "$budget" ]; then
    verdict="OVER BUDGET by $((n - budget))"
    fail=1
  fi
  echo "step: $n instructions ($(basename "$image"), budget $budget): $verdict"
  if [ -z "$first" ]; then first=$n; fi
  if [ -z "$lo" ] || [ "$n" -lt "$lo" ]; then lo=$n; fi
  if [ -z "$hi" ] || [ "$n" -gt "$hi" ]; then hi=$n; fi
done
if [ $((hi - first)) -gt "$slack" ]; then
  echo "step: GROWS WITH THE WINDOW: $first at the smallest, up to $hi (at most $slack more)"
  fail=1
fi
if [ "$fail" -ne 0 ]; then
  echo "check_step_cost.sh: FAILED (docs/targets.md, 'Instructions of one sampling step')" >&2
  exit 1
fi
echo "check_step_cost.sh: every step within $budget instructions, not growing with the window ($lo..$hi)"
