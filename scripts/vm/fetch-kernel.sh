#!/usr/bin/env bash
# Fetches Debian's packaged Linux kernel for the CAN test VM and unpacks what the VM needs.
# The package is the one linux-image-amd64 depends on today (its name carries an ABI number
# that changes, and old ones leave the mirror), resolved at run time, downloaded with
# `apt-get download` into a cache outside the repository and never installed.
# Usage: scripts/vm/fetch-kernel.sh CACHE_DIR   -> prints the directory holding vmlinuz and the
#        four CAN modules (can.ko can-raw.ko can-dev.ko vcan.ko).
# The -cloud-amd64 flavour has no CAN; this is the generic one.
set -euo pipefail
cache=${1:?usage: fetch-kernel.sh CACHE_DIR}
mkdir -p "$cache"

resolve() { apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}'; }
pkg=$(resolve || true)
if [[ -z $pkg ]]; then
  echo "fetch-kernel: linux-image-amd64 unknown to apt-cache; refreshing the package lists" >&2
  apt-get -o DPkg::Lock::Timeout=900 update >&2 || true
  pkg=$(resolve || true)
fi
[[ -n $pkg ]] || { echo "fetch-kernel: error: cannot resolve the kernel package of linux-image-amd64" >&2; exit 1; }
[[ $pkg != *cloud* ]] || { echo "fetch-kernel: error: $pkg is a cloud kernel (no CAN)" >&2; exit 1; }

out="$cache/$pkg"
if [[ -f $out/ready ]]; then
  echo "$out"
  exit 0
fi
deb=$(ls "$cache"/"${pkg}"_*.deb 2>/dev/null | head -n1 || true)
if [[ -z $deb ]]; then
  echo "fetch-kernel: downloading $pkg (apt-get download, not installed)" >&2
  if ! (cd "$cache" && apt-get download "$pkg" >&2); then
    apt-get -o DPkg::Lock::Timeout=900 update >&2 || true
    (cd "$cache" && apt-get download "$pkg" >&2)
  fi
  deb=$(ls "$cache"/"${pkg}"_*.deb | head -n1)
fi
rm -rf "$out.tmp" && mkdir -p "$out.tmp/x"
# Only the kernel image and the four CAN modules (the whole package unpacks to ~400 MB).
dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$out.tmp/x" --wildcards './boot/vmlinuz-*' \
  '*/kernel/net/can/can.ko*' '*/kernel/net/can/can-raw.ko*' '*/kernel/drivers/net/can/dev/can-dev.ko*' \
  '*/kernel/drivers/net/can/vcan.ko*'
cp "$out.tmp"/x/boot/vmlinuz-* "$out.tmp/vmlinuz"
for m in can can-raw can-dev vcan; do
  f=$(find "$out.tmp/x" -name "$m.ko*" | head -n1)
  [[ -n $f ]] || { echo "fetch-kernel: error: $pkg has no $m module" >&2; exit 1; }
  case $f in
    *.ko) cp "$f" "$out.tmp/$m.ko" ;;
    *.ko.xz) xz -dc "$f" >"$out.tmp/$m.ko" ;;
    *.ko.zst) zstd -qdc "$f" >"$out.tmp/$m.ko" ;;
    *) echo "fetch-kernel: error: unknown module compression $f" >&2; exit 1 ;;
  esac
done
rm -rf "$out.tmp/x" "$out"
mv "$out.tmp" "$out"
echo "$pkg" >"$out/ready"
echo "$out"
