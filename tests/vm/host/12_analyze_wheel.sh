#!/usr/bin/env bash
# Host check after the VM: rwtacho analyze on the count log the guest decoded from the wheel's own
# counter frames (tests/vm/12_wheel_clock_log.sh: theta_e = 1 deg, 5 ms samples of the wheel's
# clock) must name nonuniformity first.
# Usage: 12_analyze_wheel.sh FILES_DIR BUILD_DIR
set -euo pipefail
files=${1:?FILES_DIR}; build=${2:?BUILD_DIR}
log="$files/wheel_clock.csv"
[[ -s $log ]] || { echo "12_analyze_wheel: the guest printed no wheel_clock.csv" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/src/cli/rwtacho" analyze "$log" --diagnose --quiet --json "$out/a.json" ||
  { echo "12_analyze_wheel: rwtacho analyze failed on the decoded wheel log" >&2; exit 1; }
verdict=$(sed -n 's/.*"verdict": *"\([^"]*\)".*/\1/p' "$out/a.json" | head -n1)
echo "12_analyze_wheel: $(sed -n 's/.*"samples": *\([0-9]*\).*/\1/p' "$out/a.json" | head -n1) samples; verdict: $verdict"
[[ $verdict == "missing effect: nonuniformity"* ]] ||
  { echo "12_analyze_wheel: the analysis does not name nonuniformity first" >&2; exit 1; }
