#!/usr/bin/env bash
# Whether VM test 14's configuration (tests/vm/14_telemetry_grid.sh: its two speeds, TICKS, TS)
# lets the analysis name nonuniformity with strong evidence whatever the phase of the wheel's
# edges against the node's ticks: host check 14 (tests/vm/host/14_analyze_telemetry.sh) requires
# nonuniformity first on each node's decoded telemetry, and BIC charges 17 fitted pulse offsets
# 16 ln N more than one jitter sigma, so the offsets win only when the jitter's error is more than
# 8 ln N / N nats a sample (0.033 at N = 1 792). At 611 rpm a sample holds 3.666 pulses and three
# 10.998: the boundaries' phase against the pulses drifts 1.2 pulse spacings in 1 800 ticks, so how
# much of the misplacement a log shows depends on its phase (CI's failing log: the jitter's error
# 0.0312, sampling_jitter first by 7.9). The bus is made by can_bus_bench (tests/can/bus_bench.hpp:
# an edge timeline of its own, a node whose clock estimate wanders, one set lost), its counts exact
# (can.CandumpCountLog.EveryDecodedCountIsThePulsesBetweenItsBoundariesAsAReaderTakesThem); each
# phase's log is decoded and diagnosed: the verdict must name nonuniformity first with no other
# effect within the 10 of delta BIC that strong evidence needs.
# Usage: check_vm14_evidence.sh RWTACHO CAN_BUS_BENCH VM_TEST_14
set -euo pipefail
rwtacho=${1:?RWTACHO}; bench=${2:?CAN_BUS_BENCH}; vmtest=${3:?VM_TEST_14}
fail() { echo "check_vm14_evidence: $*" >&2; exit 1; }
ticks=$(sed -n 's/^TICKS=\([0-9][0-9]*\)$/\1/p' "$vmtest")
ts=$(sed -n 's/^TS=\([0-9.]*\)$/\1/p' "$vmtest")
speeds=$(sed -n 's/^ *for pair in vcan2:\([0-9]*\):[0-9]* vcan3:\([0-9]*\):[0-9]*; do$/\1 \2/p' "$vmtest")
[[ -n $ticks && -n $speeds ]] || fail "$vmtest: no TICKS= line or no 'for pair in vcan2:RPM:SEED vcan3:RPM:SEED' line"
[[ $ts == 0.02 ]] || fail "$vmtest: TS=$ts; the bench is made for Ts = 0.02 s (tests/can/bus_bench.hpp)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bad=0
for rpm in $speeds; do
  # PHASE:SEED: the first edge's phase against the ticks (us; a pulse spacing is 5.46 ms at 611 rpm)
  # and the seed of the wheel's and node's timing: three of the 5 in 70 logs where 611 rpm fell
  # short (3780:10: sampling_jitter first, as in CI, on a log of 1 789 exact counts, 16 boundaries
  # off the line; 2068:4: sampling_jitter within 10 of nonuniformity, 829.94 against 839.75;
  # 4136:8: the paper model's speed locked on the 11/3 alias, 611.16 rpm, NOT explained)
  for point in 3780:10 2068:4 4136:8; do
    phase=${point%%:*} seed=${point#*:}
    "$bench" "$rpm" "$ticks" "$phase" "$seed" >"$tmp/bus.log"
    "$rwtacho" record --decode "$tmp/bus.log" --out "$tmp/grid.csv" >/dev/null
    "$rwtacho" analyze "$tmp/grid.csv" --diagnose --quiet --json "$tmp/a.json" 2>/dev/null
    verdict=$(sed -n 's/.*"verdict": *"\([^"]*\)".*/\1/p' "$tmp/a.json" | head -n1)
    samples=$(sed -n 's/.*"samples": *\([0-9]*\).*/\1/p' "$tmp/a.json" | head -n1)
    echo "$rpm rpm, $ticks ticks, first edge at $phase us, seed $seed: $samples samples; verdict: ${verdict:0:200}"
    if [[ ! $verdict =~ ^missing\ effect:\ nonuniformity[\;,] ]]; then
      echo "check_vm14_evidence: $rpm rpm, phase $phase us, seed $seed: not nonuniformity first with strong evidence" >&2
      bad=1
    fi
  done
done
((bad == 0)) || fail "VM test 14's configuration leaves host check 14 to the phase of the run"
