#!/usr/bin/env bash
# Host check after the VM: rwtacho analyze reads the real candump -L log of the flight node's
# telemetry recorded in tests/vm/12_wheel_clock_log.sh (611 rpm, P = 18, theta_e = 1 deg, Ts =
# 0.02 s, about 1 200 samples), each sample at the boundary it had (protocol version 3's
# TEL_TIMING). The node's tick timing is then out of the counts; what is left is the wheel's own
# read-to-receive latency (between the wheel reading its counter and the frame's kernel receive
# time; in the VM the host deschedules the guest's CPU in between): real sampling jitter of the
# boundaries, of the size of the 1 deg misplacement (0.2 ms = 0.7 deg at load 12, 1 ms at load
# 14: docs/can-bench.md), which more samples than the CI budget allows would be needed to see
# through. So the analysis must name nonuniformity, or else name sampling jitter first with a
# sigma of at most half the one it names for the same counts at their ticks' nominal instants
# (the node's timing taken out of the counts). Anything else fails.
# Usage: 14_analyze_telemetry.sh FILES_DIR BUILD_DIR
set -euo pipefail
. "$(dirname "$0")/lib.inc"
check_init 14_analyze_telemetry "$@"
need tel_611.log
"$build/src/cli/rwtacho" record --decode "$files/tel_611.log" --out "$out/b.csv" || die "decoding the recorded log"
# the spread (standard deviation, s) of the node's boundary offsets, printed: the tick timing itself
spread=$(awk -F, '/^t,/ { for (i = 1; i <= NF; i++) if ($i == "boundary_offset_us") c = i; next }
  /^[0-9]/ && $c != "nan" { n++; s += $c; ss += $c * $c } END { m = s / n; printf "%.6f\n", sqrt(ss / n - m * m) * 1e-6 }' "$out/b.csv")
analyze "$files/tel_611.log" boundaries
sigma=$(jitter_sigma boundaries)
echo "$name: sampling jitter left: sigma $sigma s; the node's boundary offsets spread $spread s"
[[ ${samples:-0} -ge 1100 ]] || die "only ${samples:-0} samples decoded"
if [[ $verdict == "missing effect:"*nonuniformity* ]]; then
  echo "$name: nonuniformity named"
  exit 0
fi
[[ $verdict == "missing effect: sampling_jitter"* && $sigma != none ]] ||
  die "the analysis at the boundaries names neither nonuniformity nor sampling jitter first"
nominal_csv "$out/b.csv" "$out/n.csv"  # the same counts at their ticks' nominal instants
analyze "$out/n.csv" nominal
nominal=$(jitter_sigma nominal)
[[ $nominal != none ]] || die "the counts at their nominal ticks show no sampling jitter to take out"
awk -v a="$sigma" -v b="$nominal" 'BEGIN { exit !(a <= b / 2) }' ||
  die "the jitter left at the boundaries ($sigma s) is not at most half the one at the nominal ticks ($nominal s)"
echo "$name: nonuniformity NOT named: sampling jitter of $sigma s left at the boundaries, $nominal s at the nominal ticks"
