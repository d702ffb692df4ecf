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
# print_raw NAME FILE: the same for a raw recording, gzip'ed and base64'd on the console (a
# candump log of a 36 s run is about 0.8 MB); boot.sh decodes it back to out/files/NAME
print_raw() {
  t0=$(cut -d' ' -f1 /proc/uptime)
  echo "RWTACHO-VM-FILE-BEGIN $1.gz.b64"; gzip -c "$2" | base64; echo "RWTACHO-VM-FILE-END"
  echo "print_raw $1: $(wc -c <"$2") bytes in $(awk -v a="$t0" -v b="$(cut -d' ' -f1 /proc/uptime)" 'BEGIN { print b - a }') s"
}
# wait_for LOG ID: until the candump log LOG holds a frame with id ID (at most 20 s: the VM is slow)
wait_for() { i=0; until grep -q " $2#" "$1" 2>/dev/null; do i=$((i + 1)); [ $i -le 200 ] || fail "no $2 frame on the bus"; sleep 0.1; done; }
# The tick-timing bound measured by 08_tick_timing.sh in this boot (us), and the sampling period
# it allows: the core takes a bound of at most Ts/2, so Ts = the larger of MIN_S and 2 D, in
# whole tenths of a second.
tick_timing_us() { [ -s /tmp/rwtacho-tick-timing-us ] || fail "no tick timing measured (08_tick_timing.sh must run first)"; cat /tmp/rwtacho-tick-timing-us; }
ts_for() { awk -v d="$1" -v min="$2" 'BEGIN { t = int((2 * d / 1e6) * 10 + 0.999) / 10; if (t < min) t = min; printf "%.1f\n", t }'; }
