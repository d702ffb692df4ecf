#!/usr/bin/env bash
# Whether the analysis's start finds the speed of a log whose first block cannot tell it from a
# near-alias one. At 611 rpm (P 18, Ts 0.02 s) a sample holds 3.666 pulses and three 10.998, so the
# boundaries' phase against the pulses drifts only 1.2 pulse spacings over 1 800 ticks: on the
# first block of the progressive start (256 samples) a band of speeds some 0.001 count a sample
# wide fits the exact counts equally well. On the bench's log at first edge 4136 us, seed 8 (one
# of the five in 70 at 611 rpm that fell short in docs/can-bench.md) the start's refit ended at
# 611.16 rpm, off by 0.6 pulses over the next block, and never came back: the paper model's error
# was 4.0 nats/sample and the diagnosis "acceleration, NOT explained". With the right speed the
# paper model leaves only the 1 deg nonuniformity and the sampling's jitter-like misplacement
# (error well under 1), and the diagnosis explains the log.
# Usage: check_alias_start.sh RWTACHO CAN_BUS_BENCH
set -euo pipefail
rwtacho=${1:?RWTACHO}; bench=${2:?CAN_BUS_BENCH}
fail() { echo "check_alias_start: $*" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bench" 611 1800 4136 8 >"$tmp/bus.log"
"$rwtacho" record --decode "$tmp/bus.log" --out "$tmp/grid.csv" >/dev/null
"$rwtacho" analyze "$tmp/grid.csv" --diagnose --quiet --json "$tmp/a.json" 2>/dev/null
before=$(sed -n 's/^ *"error_before": *\([-0-9.e+]*\),.*/\1/p' "$tmp/a.json" | head -n1)
explained=$(sed -n 's/^ *"explained": *\([a-z]*\),.*/\1/p' "$tmp/a.json" | head -n1)
verdict=$(sed -n 's/.*"verdict": *"\([^"]*\)".*/\1/p' "$tmp/a.json" | head -n1)
echo "611 rpm, 1800 ticks, first edge at 4136 us, seed 8: paper model error $before nats/sample; verdict: ${verdict:0:200}"
[[ -n $before && -n $explained ]] || fail "no error_before or explained in the analysis's JSON"
awk -v e="$before" 'BEGIN { exit !(e < 1.0) }' ||
  fail "the paper model's error is $before nats/sample (>= 1): the start locked onto a wrong speed"
[[ $explained == true ]] || fail "the diagnosis does not explain the log"
