#!/usr/bin/env bash
# The step-cost gate (ctest bench_step_instructions, tests/bench/target/CMakeLists.txt): counts
# the instructions of one SpeedTask::step in each image (step_cost.cpp at windows 1, 18, 128)
# and fails when any count exceeds BUDGET, or when the counts are not flat in the window: they
# may differ by at most BUDGET / 50 (a loop over the window's entries would add over a hundred
# instructions at window 128).
# usage: check_step_cost.sh BUDGET MACHINE "QEMU OPTIONS" IMAGE...
set -euo pipefail
budget=$1 machine=$2 options=$3
shift 3
here=$(dirname "$0")
fail=0 lo='' hi=''
for image in "$@"; do
  n=$("$here/count_instructions.sh" "$machine" "$options" "$image") || exit $?
  verdict=ok
  if [ "$n" -gt "$budget" ]; then
    verdict="OVER BUDGET by $((n - budget))"
    fail=1
  fi
  echo "step: $n instructions ($(basename "$image"), budget $budget): $verdict"
  if [ -z "$lo" ] || [ "$n" -lt "$lo" ]; then lo=$n; fi
  if [ -z "$hi" ] || [ "$n" -gt "$hi" ]; then hi=$n; fi
done
if [ $((hi - lo)) -gt $((budget / 50)) ]; then
  echo "step: NOT FLAT in the window: $lo..$hi instructions (at most $((budget / 50)) apart)"
  fail=1
fi
if [ "$fail" -ne 0 ]; then
  echo "check_step_cost.sh: FAILED (docs/targets.md, 'Instructions of one sampling step')" >&2
  exit 1
fi
echo "check_step_cost.sh: every step within $budget instructions, flat in the window ($lo..$hi)"
