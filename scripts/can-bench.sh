#!/usr/bin/env bash
# The CAN benchmark (docs/can-bench.md): boots the CAN test VM (scripts/vm/, QEMU software
# emulation: this machine's kernel has no CAN, so there is no native run) with
# tests/vm-bench/*.sh instead of the tests and prints the guest's BENCH lines: the wheel rates
# the flight node sustains without loss, and the counter-frame-to-telemetry latency.
# Not a test: it has no verdict beyond the guest finishing. Usage:
#   scripts/can-bench.sh [BUILD_DIR]     (default build/host-release; needs the rwtacho binary)
#   RWTACHO_BENCH_SECONDS=N              flight-node run length per case (default 6)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/host-release}
rwtacho="$build/src/cli/rwtacho"
[[ -x $rwtacho ]] || { echo "can-bench: error: $rwtacho not built" >&2; exit 1; }
command -v qemu-system-x86_64 >/dev/null || { echo "can-bench: error: qemu-system-x86_64 is not installed" >&2; exit 1; }
cache=${RWTACHO_VM_CACHE:-/var/cache/rwtacho-vm}
mkdir -p "$cache" 2>/dev/null && [[ -w $cache ]] || cache="$build/vm-cache"
kdir=$(scripts/vm/fetch-kernel.sh "$cache")
work="$build/can-bench"
rm -rf "$work" && mkdir -p "$work/tests"
cp tests/vm/lib.inc tests/vm-bench/*.sh "$work/tests/"
echo 800 >"$work/tests/time-limit"  # seconds per guest script (the tests' limit is 150)
if [[ -n ${RWTACHO_BENCH_SECONDS:-} ]]; then
  sed -i "1i RWTACHO_BENCH_SECONDS=$RWTACHO_BENCH_SECONDS" "$work"/tests/*.sh
fi
scripts/vm/make-initramfs.sh "$kdir" "$work/initramfs.cpio.gz" "$work/tests" "$rwtacho"
echo "can-bench: host $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"
rc=0
scripts/vm/boot.sh "$kdir" "$work/initramfs.cpio.gz" "$work/out" "${RWTACHO_VM_TIMEOUT:-900}" || rc=1
grep -E '^BENCH ' "$work/out/console.log" || true
echo "can-bench: load average after $(cut -d' ' -f1-3 /proc/loadavg)"
exit $rc
