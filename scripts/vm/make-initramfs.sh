#!/usr/bin/env bash
# Builds the CAN test VM's initramfs without root: busybox-static, the kernel's four CAN
# modules, can-utils and the given programs with the shared libraries they link (Debian's
# can-utils are dynamically linked), the guest test scripts and the guest's /init.
# Usage: scripts/vm/make-initramfs.sh KERNEL_DIR OUT.cpio.gz TESTS_DIR [PROGRAM...]
#   KERNEL_DIR  from fetch-kernel.sh; TESTS_DIR: *.sh run in the guest in name order, plus
#   whatever else they need (copied to /tests); PROGRAM: copied to /usr/bin.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
kdir=${1:?KERNEL_DIR}; out=${2:?OUT}; tests=${3:?TESTS_DIR}; shift 3

bb=/bin/busybox
[[ -x $bb ]] && $bb --help 2>&1 | head -n1 | grep -qi busybox && ! ldd $bb >/dev/null 2>&1 ||
  { echo "make-initramfs: error: $bb is not busybox-static (apt-get install busybox-static)" >&2; exit 1; }

root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
mkdir -p "$root"/{bin,sbin,usr/bin,lib/modules,proc,sys,dev,tmp,tests,etc}
cp $bb "$root/bin/busybox"
cp "$kdir"/{can,can-raw,can-dev,vcan}.ko "$root/lib/modules/"

progs=()
for t in candump cansend cangen canplayer cansequence cangw; do
  p=$(command -v "$t" || true)
  [[ -n $p ]] && progs+=("$p")
done
for t in candump cansend cangen canplayer; do
  command -v "$t" >/dev/null || { echo "make-initramfs: error: $t missing (apt-get install can-utils)" >&2; exit 1; }
done
progs+=("$@")
for p in "${progs[@]}"; do
  [[ -x $p ]] || { echo "make-initramfs: error: $p is not an executable" >&2; exit 1; }
  cp "$p" "$root/usr/bin/"
  # every shared library and the dynamic loader, at the same path as on the host
  ldd "$p" 2>/dev/null | awk '/=> \//{print $3} /^\t\/lib/{print $1}' | while read -r lib; do
    mkdir -p "$root$(dirname "$lib")"
    [[ -e $root$lib ]] || cp -L "$lib" "$root$lib"
  done
done
cp -r "$tests"/. "$root/tests/"
cp "$here/guest-init.sh" "$root/init"
chmod +x "$root/init"
(cd "$root" && find . | $bb cpio -o -H newc 2>/dev/null) | gzip -1 >"$out"
