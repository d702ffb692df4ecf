#!/usr/bin/env bash
# Boots the CAN test VM (Debian's kernel in QEMU, software emulation: no KVM here) and returns
# the guest's verdict. QEMU exits 0 whatever happens inside, so the verdict comes only from the
# RWTACHO-VM-DONE line the guest prints on the serial console, under a hard timeout.
# Usage: scripts/vm/boot.sh KERNEL_DIR INITRAMFS OUT_DIR [TIMEOUT_SEC]
#   OUT_DIR/console.log  the whole console, escape codes and \r stripped
#   OUT_DIR/files/NAME   files a guest test printed between RWTACHO-VM-FILE-BEGIN NAME / -END
#                        (NAME.gz.b64: a raw recording, gzip'ed and base64'd: decoded to NAME)
# Exit: 0 all guest tests passed, 1 a test failed or the guest gave no verdict, 2 usage.
set -euo pipefail
kdir=${1:?KERNEL_DIR}; initrd=${2:?INITRAMFS}; out=${3:?OUT_DIR}; limit=${4:-240}
mkdir -p "$out/files"
raw="$out/console.raw"
# -machine pc: microvm hung in about 1 boot in 7 here, pc never in over 100. -m 64 fails
# silently; 256 MiB boots.
set +e
timeout --kill-after=5 "$limit" qemu-system-x86_64 -machine pc -accel tcg -m 256 -smp 1 -nographic \
  -monitor none -no-reboot -nic none -kernel "$kdir/vmlinuz" -initrd "$initrd" \
  -append "console=ttyS0 panic=-1 quiet loglevel=1" </dev/null >"$raw" 2>&1
qrc=$?
set -e
# SeaBIOS writes escape codes and \r to the serial port.
sed -e 's/\x1b\[[0-9;?]*[A-Za-z]//g' -e 's/\x1bc//g' -e 's/\r//g' "$raw" >"$out/console.log"
awk -v dir="$out/files" '
  /^RWTACHO-VM-FILE-END/ { if (f != "") close(f); f = ""; next }
  f != "" { print > f; next }
  /^RWTACHO-VM-FILE-BEGIN / { f = dir "/" $2; printf "" > f; next }' "$out/console.log"
for f in "$out"/files/*.gz.b64; do
  [[ -e $f ]] || continue
  if base64 -d "$f" | gunzip >"${f%.gz.b64}"; then rm -f "$f"
  else echo "boot.sh: warning: $(basename "$f") did not decode (the console cut it?)" >&2; rm -f "${f%.gz.b64}"; fi
done
grep -E '^RWTACHO-VM-(BOOTED|RESULT|DONE)|^RWTACHO-VM: ' "$out/console.log" || true
if ((qrc == 124 || qrc == 137)); then
  echo "boot.sh: FAIL: the VM did not finish within ${limit}s (console: $out/console.log)" >&2
  tail -n 20 "$out/console.log" >&2
  exit 1
fi
done_line=$(grep -E '^RWTACHO-VM-DONE ' "$out/console.log" | tail -n1 || true)
if [[ -z $done_line ]]; then
  echo "boot.sh: FAIL: the guest printed no verdict (qemu exit $qrc; console: $out/console.log)" >&2
  tail -n 20 "$out/console.log" >&2
  exit 1
fi
if [[ $done_line =~ pass=([0-9]+)\ fail=([0-9]+) ]] && ((BASH_REMATCH[2] == 0 && BASH_REMATCH[1] > 0)); then
  exit 0
fi
echo "boot.sh: FAIL: $done_line (console: $out/console.log)" >&2
exit 1
