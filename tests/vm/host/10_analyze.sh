#!/usr/bin/env bash
# Host check after the VM: rwtacho analyze reads the real candump -L log the guest recorded in
# tests/vm/10_e2e_speeds.sh (600 rpm, theta_e = 1 deg, telemetry frames only) and gives a verdict.
# What it names is printed, not asserted: the VM's sampling ticks are off by milliseconds
# (tests/vm/08_tick_timing.sh), which at 600 rpm is several degrees of wheel angle against 1 deg of
# misplacement, and a few dozen samples are far fewer than nonuniformity's 17 parameters need
# (docs/analysis.md), so the analysis rightly names sampling jitter there.
# Usage: 10_analyze.sh FILES_DIR BUILD_DIR
set -euo pipefail
files=${1:?FILES_DIR}; build=${2:?BUILD_DIR}
log="$files/tel_600.log"
[[ -s $log ]] || { echo "10_analyze: the guest printed no tel_600.log" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/src/cli/rwtacho" analyze "$log" --diagnose --quiet --json "$out/a.json" ||
  { echo "10_analyze: rwtacho analyze failed on the recorded log" >&2; exit 1; }
n=$(sed -n 's/.*"samples": *\([0-9]*\).*/\1/p' "$out/a.json" | head -n1)
verdict=$(sed -n 's/.*"verdict": *"\([^"]*\)".*/\1/p' "$out/a.json" | head -n1)
echo "10_analyze: $n samples from the recorded candump -L log; verdict: $verdict"
[[ ${n:-0} -ge 15 ]] || { echo "10_analyze: only ${n:-0} samples decoded" >&2; exit 1; }
