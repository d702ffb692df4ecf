# Helpers for the guest tests (busybox sh). Sourced by tests/vm/*.sh; runs natively too.
fail() { echo "FAIL: $*"; exit 1; }
# kv FILE KEY: the value of KEY=value in FILE
kv() { sed -n "s/^$2=//p" "$1" | head -n1; }
# meta CSV KEY: the value of "# KEY: value" in a count log
meta() { sed -n "s/^# $2: //p" "$1" | head -n1; }
# stop PID...: SIGTERM, then wait
stop() { for p in "$@"; do kill -TERM "$p" 2>/dev/null || true; done; for p in "$@"; do wait "$p" 2>/dev/null || true; done; }
# print_file NAME FILE: hands FILE to the host (scripts/vm/boot.sh puts it in out/files/NAME)
print_file() { echo "RWTACHO-VM-FILE-BEGIN $1"; cat "$2"; echo "RWTACHO-VM-FILE-END"; }
# wait_for LOG ID: until the candump log LOG holds a frame with id ID (at most 20 s: the VM is slow)
wait_for() { i=0; until grep -q " $2#" "$1" 2>/dev/null; do i=$((i + 1)); [ $i -le 200 ] || fail "no $2 frame on the bus"; sleep 0.1; done; }
