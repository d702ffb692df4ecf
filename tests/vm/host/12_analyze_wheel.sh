#!/usr/bin/env bash
# Host check after the VM: rwtacho analyze on the count log decoded here from the raw candump of
# the wheel's own frames (tests/vm/14_telemetry_grid.sh: 613 rpm, theta_e = 1 deg, 5 ms samples
# of the wheel's clock) must name nonuniformity first.
# Usage: 12_analyze_wheel.sh FILES_DIR BUILD_DIR
set -euo pipefail
. "$(dirname "$0")/lib.inc"
check_init 12_analyze_wheel "$@"
need_raw wheel_bus.log
# decoded here from the raw recording, as the guest did (tests/vm/14_telemetry_grid.sh)
"$build/src/cli/rwtacho" record --decode "$files/wheel_bus.log" --wheel --ts 0.005 --pulses-per-rev 18 \
  --out "$out/wheel_clock.csv" >/dev/null || die "decoding the wheel's frames failed"
analyze "$out/wheel_clock.csv" wheel_clock
[[ $verdict == "missing effect: nonuniformity"* ]] || die "the analysis does not name nonuniformity first"
