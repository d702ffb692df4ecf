#!/usr/bin/env bash
# CI part: the CAN tests on a real Linux CAN stack (vcan). The CI machine's kernel has no CAN
# (socket(PF_CAN) fails with EAFNOSUPPORT), so the tests boot Debian's packaged kernel in QEMU
# (scripts/vm/) and run tests/vm/*.sh inside it; where the host has a vcan0 up, they also run
# natively. A skip happens only when QEMU itself cannot run, with a loud message; set
# RWTACHO_REQUIRE_CAN_VM=1 to make that a failure too.
# Usage: scripts/ci/can-vm.sh [BUILD_DIR]   (default build/host-release; needs the rwtacho binary)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/host-release}
start=$(date +%s)
rwtacho="$build/src/cli/rwtacho"
[[ -x $rwtacho ]] || { echo "can-vm: error: $rwtacho not built" >&2; exit 1; }

loud_skip() {
  echo "############################################################################" >&2
  echo "## can-vm: SKIPPED: the CAN tests on vcan did NOT run: $1" >&2
  echo "############################################################################" >&2
  [[ ${RWTACHO_REQUIRE_CAN_VM:-0} == 1 ]] && exit 1
  exit 0
}
if ! command -v qemu-system-x86_64 >/dev/null; then loud_skip "qemu-system-x86_64 is not installed"; fi
qemu-system-x86_64 --version >/dev/null 2>&1 || loud_skip "qemu-system-x86_64 does not run here"

cache=${RWTACHO_VM_CACHE:-/var/cache/rwtacho-vm}
mkdir -p "$cache" 2>/dev/null && [[ -w $cache ]] || cache="$build/vm-cache"
kdir=$(scripts/vm/fetch-kernel.sh "$cache")
work="$build/can-vm"
rm -rf "$work" && mkdir -p "$work"
scripts/vm/make-initramfs.sh "$kdir" "$work/initramfs.cpio.gz" tests/vm "$rwtacho"
rc=0
scripts/vm/boot.sh "$kdir" "$work/initramfs.cpio.gz" "$work/out" "${RWTACHO_VM_TIMEOUT:-420}" || rc=1
# Host-side checks of what the guest recorded (independent decoders: python-can, canmatrix).
for check in tests/vm/host/*.sh; do
  [[ -e $check ]] || continue
  if ((rc == 0)); then
    if bash "$check" "$work/out/files" "$build"; then echo "can-vm: host check $(basename "$check") PASS"
    else echo "can-vm: host check $(basename "$check") FAIL" >&2; rc=1; fi
  fi
done
if [[ -e /sys/class/net/vcan0 ]]; then
  echo "can-vm: the host has vcan0: running the same tests natively"
  top=$(pwd); bindir=$(realpath "$build/src/cli")
  for t in tests/vm/*.sh; do
    d="$work/native/$(basename "$t" .sh)"; mkdir -p "$d"
    if (cd "$d" && PATH="$bindir:$PATH" RWTACHO_IN_VM=0 sh "$top/$t") >"$d.log" 2>&1; then
      echo "can-vm: native $(basename "$t") PASS"
    else echo "can-vm: native $(basename "$t") FAIL (log $d.log)" >&2; rc=1; fi
  done
fi
echo "can-vm: $( ((rc == 0)) && echo PASSED || echo FAILED ) in $(( $(date +%s) - start )) s"
exit $rc
