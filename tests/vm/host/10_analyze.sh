#!/usr/bin/env bash
# Host check after the VM: rwtacho analyze reads the real candump -L log the guest recorded in
# tests/vm/10_e2e_speeds.sh (600 rpm, theta_e = 1 deg, Ts = 0.1 s, telemetry frames only). Each
# sample is placed at the boundary it had (TEL_TIMING, protocol version 3): the node's tick timing
# (about 1 ms, 4 deg of wheel angle at 600 rpm) is then accounted for, and the analysis must not
# name sampling jitter, or (the wheel's own read-to-receive latency is real jitter, which grows
# with the machine's load: docs/can-bench.md) the paper's model must explain the counts at their
# boundaries at least twice as well (half the error, nats/sample) as the same counts at their ticks'
# nominal instants. (21 samples are too few for the fitted sigma to mean anything.) Nonuniformity
# cannot be named here: 600 rpm at P = 18 and Ts = 0.1 s is exactly one revolution per sample,
# every pulse in every count (docs/can-bench.md: 611 rpm at Ts = 0.02 s, 1 500 samples).
# Usage: 10_analyze.sh FILES_DIR BUILD_DIR
set -euo pipefail
. "$(dirname "$0")/lib.inc"
check_init 10_analyze "$@"
need tel_600.log
"$build/src/cli/rwtacho" record --decode "$files/tel_600.log" --out "$out/b.csv" || die "decoding the recorded log"
nominal_csv "$out/b.csv" "$out/n.csv"  # the same counts at their ticks' nominal instants
analyze "$out/n.csv" nominal
analyze "$out/b.csv" boundaries
[[ ${samples:-0} -ge 15 ]] || die "only ${samples:-0} samples decoded"
[[ $verdict == *sampling_jitter* ]] || exit 0
eb=$(error_before boundaries); en=$(error_before nominal)
echo "$name: the paper's model's error: $eb nats/sample at the boundaries, $en at the nominal ticks"
awk -v a="$eb" -v b="$en" 'BEGIN { exit !(a <= b / 2) }' ||
  die "with each sample at its boundary the analysis still names sampling jitter, and explains the counts no better"
