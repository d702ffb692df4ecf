#!/usr/bin/env bash
# Host check after the VM: rwtacho analyze reads the real candump -L log of the flight node's
# telemetry recorded in tests/vm/12_wheel_clock_log.sh (611 rpm, P = 18, theta_e = 1 deg, Ts =
# 0.02 s, about 1 600 samples), each sample at the boundary it had (protocol version 3's
# TEL_TIMING). The node's tick timing is then out of the counts; what is left is the wheel's own
# read-to-receive latency (between the wheel reading its counter and the frame's kernel receive
# time; in the VM the host deschedules the guest's CPU in between): real sampling jitter of the
# boundaries, 0.2 ms (0.7 deg at 611 rpm) in the runs of docs/can-bench.md, the size of the 1 deg
# misplacement. So the analysis must name nonuniformity, or else name sampling jitter first with a
# sigma of at most a third of the spread of the node's own boundary offsets: the node's timing
# taken out, the jitter left not the node's (at the nominal ticks the jitter it names is the
# node's: sigma 1.35 ms against offsets spread 1.2-2.2 ms). Anything else fails.
# Usage: 14_analyze_telemetry.sh FILES_DIR BUILD_DIR
set -euo pipefail
. "$(dirname "$0")/lib.inc"
check_init 14_analyze_telemetry "$@"
need tel_611.log
"$build/src/cli/rwtacho" record --decode "$files/tel_611.log" --out "$out/b.csv" || die "decoding the recorded log"
# the spread (standard deviation, s) of the node's boundary offsets: the tick timing itself
spread=$(awk -F, '/^t,/ { for (i = 1; i <= NF; i++) if ($i == "boundary_offset_us") c = i; next }
  /^[0-9]/ && $c != "nan" { n++; s += $c; ss += $c * $c } END { m = s / n; printf "%.6f\n", sqrt(ss / n - m * m) * 1e-6 }' "$out/b.csv")
analyze "$files/tel_611.log" boundaries
sigma=$(python3 -c 'import json, sys
p = json.load(open(sys.argv[1])).get("final_params", {}).get("sampling_jitter", {}).get("params", {})
print(p.get("sigma", "none"))' "$out/boundaries.json")
echo "$name: sampling jitter left: sigma $sigma s; the node's boundary offsets spread $spread s"
[[ ${samples:-0} -ge 1400 ]] || die "only ${samples:-0} samples decoded"
if [[ $verdict == "missing effect:"*nonuniformity* ]]; then
  echo "$name: nonuniformity named"
  exit 0
fi
[[ $verdict == "missing effect: sampling_jitter"* && $sigma != none ]] ||
  die "the analysis at the boundaries names neither nonuniformity nor sampling jitter first"
awk -v a="$sigma" -v b="$spread" 'BEGIN { exit !(a <= b / 3) }' ||
  die "the jitter left ($sigma s) is not well below the node's own tick timing ($spread s): the boundaries did not take it out"
echo "$name: nonuniformity NOT named: sampling jitter of $sigma s is left (the node's timing, $spread s, taken out)"
