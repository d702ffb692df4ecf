#!/usr/bin/env bash
# Host check after the VM: the DBC against real-vcan traffic (issue 9: "the DBC is checked
# against the encoder by an independent decoder"): the flight nodes' telemetry that candump
# recorded in the guest (tests/vm/14_telemetry_grid.sh, bus_613.log and bus_437.log), read by
# python-can and decoded with docs/rwtacho.dbc by canmatrix, must give every set's sample index,
# count and averaged speed exactly as rwtacho decodes them from the same log
# (tests/vm/host/check_bus_dbc.py); every frame must be a message of the DBC.
# Usage: 16_dbc_on_bus.sh FILES_DIR BUILD_DIR
set -euo pipefail
. "$(dirname "$0")/lib.inc"
check_init 16_dbc_on_bus "$@"
dbc=$(dirname "$0")/../../../docs/rwtacho.dbc
for rpm in 613 437; do
  need_raw bus_$rpm.log
done
for rpm in 613 437; do
  "$build/src/cli/rwtacho" record --decode "$files/bus_$rpm.log" --boundaries received --out "$out/rcv_$rpm.csv" \
    >/dev/null || die "$rpm rpm: decoding the telemetry failed"
  /usr/bin/python3 "$(dirname "$0")/check_bus_dbc.py" "$files/bus_$rpm.log" "$dbc" "$out/rcv_$rpm.csv" \
    2> >(grep -v 'is not supported' >&2) | sed "s/^/$name: $rpm rpm: /" || die "$rpm rpm: the DBC decodes the bus otherwise"
done
