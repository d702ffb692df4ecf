#!/usr/bin/env bash
# The capture-step gate (ctest bench_capture_step_instructions, tests/bench/target/CMakeLists.txt):
# counts the instructions of one SpeedTask::sampleWithCapture in each capture_cost.cpp image
# (count_instructions.sh --from-marker: gdb runs QEMU to measureBegin, then the execution log
# counts to measureEnd) and divides by the edges of the sample (P x rpm x Ts / 60, Ts 0.1 s).
# Fails when an image costs more per edge than its budget. Instruction counts under QEMU are
# deterministic: a benchmark gate, not a timed test.
# usage: check_capture_cost.sh MACHINE "QEMU OPTIONS" P MILLIRPM BUDGET_PER_EDGE IMAGE [P ... IMAGE]...
set -euo pipefail
machine=$1 options=$2
shift 2
here=$(dirname "$0")
fail=0
while [ $# -gt 0 ]; do
  [ $# -ge 4 ] || { echo "check_capture_cost.sh: want P MILLIRPM BUDGET IMAGE, got: $*" >&2; exit 2; }
  p=$1 millirpm=$2 budget=$3 image=$4
  shift 4
  n=$("$here/count_instructions.sh" --from-marker "$machine" "$options" "$image") || exit $?
  # edges per sample = P millirpm / 600 000 (Ts 0.1 s); per edge = n 600 000 / (P millirpm)
  per=$((n * 600000 / (p * millirpm)))
  verdict=ok
  if [ "$per" -gt "$budget" ]; then
    verdict="OVER BUDGET by $((per - budget)) per edge"
    fail=1
  fi
  echo "capture step: $n instructions, $per per edge ($(basename "$image"), P $p, $millirpm millirpm, budget $budget per edge): $verdict"
done
if [ "$fail" -ne 0 ]; then
  echo "check_capture_cost.sh: FAILED (docs/targets.md, 'The step with a capture estimator')" >&2
  exit 1
fi
echo "check_capture_cost.sh: every capture step within its budget per edge"
