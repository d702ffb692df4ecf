#!/usr/bin/env bash
# Host check after the VM: rwtacho analyze on the flight nodes' own telemetry, decoded here from
# the raw candump logs the guest recorded (tests/vm/14_telemetry_grid.sh: 613 and 437 rpm,
# theta_e = 1 deg, Ts = 0.02 s, each count exact between two tick instants on the wheel's clock)
# must name nonuniformity first, and the error must fall with the effects it names: to under half
# the paper's model's (the analysis' fit of the 17 offsets does not always reach the counts' floor:
# one 437 rpm log ended at 0.11 nats/sample from 0.34, "NOT explained", the others at 6e-06).
# Nonuniformity first needs evidence: BIC charges its 17 offsets 16 ln N more than one sampling
# jitter sigma, and at 611 rpm (the speed until this session) the evidence a log held depended on
# its phase (a log of 1 792 exact counts named sampling_jitter first by 7.9); the speeds are chosen
# so it does not (tests/vm/14_telemetry_grid.sh, tests/can/check_vm14_evidence.sh).
# Usage: 14_analyze_telemetry.sh FILES_DIR BUILD_DIR
set -euo pipefail
. "$(dirname "$0")/lib.inc"
check_init 14_analyze_telemetry "$@"
for rpm in 613 437; do
  need_raw bus_$rpm.log
done
for rpm in 613 437; do
  # the telemetry as candump recorded it, decoded here (the guest decoded it too, with the same
  # build): its boundaries on the wheel's clock
  "$build/src/cli/rwtacho" record --decode "$files/bus_$rpm.log" --out "$out/grid_$rpm.csv" >/dev/null ||
    die "$rpm rpm: decoding the telemetry failed"
  [[ $(sed -n 's/^# can_boundaries: //p' "$out/grid_$rpm.csv") == grid ]] || die "$rpm rpm: not decoded on the grid"
  analyze "$out/grid_$rpm.csv" tel_$rpm
  [[ ${samples:-0} -ge 1500 ]] || die "$rpm rpm: only ${samples:-0} samples"
  [[ $verdict == "missing effect: nonuniformity"* ]] || die "$rpm rpm: the analysis does not name nonuniformity first"
  eb=$(error_before tel_$rpm); ea=$(final_error tel_$rpm)
  echo "$name: $rpm rpm: error $eb -> $ea nats/sample"
  awk -v a="$ea" -v b="$eb" 'BEGIN { exit !(b > 0 && a < b / 2) }' || die "$rpm rpm: the error does not fall"
done
