#!/usr/bin/env bash
# Host check after the VM: rwtacho analyze on the count log the guest decoded from the wheel's own
# counter frames (tests/vm/12_wheel_clock_log.sh: theta_e = 1 deg, 5 ms samples of the wheel's
# clock) must name nonuniformity first.
# Usage: 12_analyze_wheel.sh FILES_DIR BUILD_DIR
set -euo pipefail
. "$(dirname "$0")/lib.inc"
check_init 12_analyze_wheel "$@"
need wheel_clock.csv
analyze "$files/wheel_clock.csv" wheel_clock
[[ $verdict == "missing effect: nonuniformity"* ]] || die "the analysis does not name nonuniformity first"
