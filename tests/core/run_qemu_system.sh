#!/usr/bin/env bash
# Runs a bare-metal test image under qemu-system-arm with semihosting: ctest's emulator for the
# Cortex-M presets (cmake/RwtachoEmulator.cmake). ctest passes the image and its arguments after
# the emulator, so they become the semihosting command line (platform/runtime/cortex_m reads it
# into argv). Semihosting output is routed to stdout (by default QEMU writes it to stderr), and
# the image's exit status (SYS_EXIT_EXTENDED) is QEMU's. No display, no default devices.
# usage: run_qemu_system.sh QEMU MACHINE [QEMU OPTION...] -- IMAGE [ARG...]
set -euo pipefail
qemu=$1 machine=$2
shift 2
extra=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  extra+=("$1")
  shift
done
if [ $# -lt 2 ]; then
  echo "run_qemu_system.sh: usage: QEMU MACHINE [QEMU OPTION...] -- IMAGE [ARG...]" >&2
  exit 2
fi
image=$2
shift 2
cmdline="arg=$(basename "$image")"
for a in "$@"; do
  cmdline+=",arg=${a//,/,,}"  # QEMU option syntax: a literal comma is doubled
done
exec timeout --foreground "${RWTACHO_QEMU_TIMEOUT:-900}" "$qemu" -M "$machine" "${extra[@]}" -nodefaults -nic none -display none \
  -monitor none -chardev stdio,id=semihosting \
  -semihosting-config "enable=on,target=native,chardev=semihosting,$cmdline" -kernel "$image"
