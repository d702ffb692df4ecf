# Faults on real vcan: the wheel injects (by real cansend command frames) missed and spurious
# pulses, a dead pulse and a stuck counter; the flight node's monitor flags and latches each in
# telemetry and clears after CMD_FSW_CLEAR_FAULT. Then a restarting and a silent wheel.
# The flight node runs with the tick-timing bound d that 08_tick_timing.sh measured in this boot.
# Only a fault that moves a sample's count beyond the node's band can be flagged, and the band of
# the samples that must latch the fault (persist = 3 consecutive, the core's default) is wider
# than the healthy one by two terms the node computes (include/rwtacho/core/band_monitor.hpp):
#  - the tick timing, J = r d (1 + 1/window) with r the pulse rate bound (up to the reference
#    plus the plausibility limit times d/Ts): relative to the count about (d/Ts)(1 + 1/window)
#    (1 + maxRpm/rpm d/Ts), falling with Ts;
#  - the acceleration drift a (lag + 1)/2, a = maxAccel P Ts^2/60: a flagged sample does not
#    enter the window, so the reference is held and ages by 2 per flagged sample (lag = window,
#    then window + 2, window + 4): relative about maxAccel Ts/rpm (window + 2 (persist-1) + 1)/2,
#    growing with Ts.
# fault_ts picks the shortest Ts (0.1 s steps up to the core's 2 s) at which both together, plus
# two counts of rounding, are at most half the fault's relative size f (one edge in 3 missed or
# doubled: 33 %; the dead pulse of a P = 4 tacho: 25 %; a stuck counter: 100 %). The node's
# acceleration bound is set to 10 rpm/s (--max-accel: the wheel here turns at constant speed, so
# that is a true bound and a tighter band, not a looser one); with the default 100 rpm/s the
# drift alone left a dead pulse inside the third sample's band whenever 08 measured 38 ms or more
# (Ts 1.1 s). A bound d at which no Ts <= 2 s separates the fault from the band fails by name.
# The assertion is on the node's own band: the count the fault leaves is compared with
# the healthy band the node published before the fault, and a fault left inside it fails the test
# by name (the test's design, not the monitor, would then be wrong).
set -e
. "$(dirname "$0")/lib.inc"
NAVG=8
ACCEL=10      # rpm/s: the monitor's drift allowance (the wheel turns at constant speed)
MAXRPM=6000
D=$(tick_timing_us)
# CMD_WHEEL_EFFECT (0x191): seq, effect, param (LE16), duration ms (LE16), 0, 0
effect() { cansend vcan0 "191#01$1$2$3"0000; }
clear_fault() { cansend vcan0 302#01C1; }
le16() { printf '%02X%02X' $(($1 % 256)) $(($1 / 256)); }
# fault_ts D F MIN RPM P: the shortest Ts (whole tenths, at least MIN and 2 D, at most the
# core's 2 s) whose band widening (above) is at most half the fault's relative size F; "none"
# when no Ts <= 2 s has it
fault_ts() { awk -v d="$1" -v f="$2" -v min="$3" -v rpm="$4" -v p="$5" -v n=$NAVG -v acc=$ACCEL -v maxrpm=$MAXRPM \
  -v persist=3 'BEGIN { f = f < 0 ? -f : f; d /= 1e6
  for (i = 1; i <= 20; i++) { t = i / 10; if (t + 1e-9 < min || t + 1e-9 < 2 * d) continue
    x = rpm * p * t / 60; lag = n + 2 * (persist - 1)
    drift = acc * t / rpm * (lag + 1) / 2
    timing = d / t * (1 + 1 / n) * (1 + maxrpm / rpm * d / t + drift)
    if (drift + timing + 2 / x <= f / 2) { printf "%.1f\n", t; exit } }
  print "none" }'; }
run_fault_once() {  # NAME EFFECT PARAM_LE16 low|high RPM P CHANGE (the fault's relative count change) [MIN_TS]
  name=$1; RPM=$5; P=$6
  TS=$(fault_ts "$D" "$7" "${8:-0.2}" "$RPM" "$P")
  [ "$TS" != none ] || fail "$name: a tick-timing bound of $D us widens the band by more than half this fault at any Ts <= 2 s: the machine's timing is too poor to test it"
  hold=$(awk -v t="$TS" 'BEGIN { print int(8 * t * 1000) }')
  echo "$(cut -d" " -f1 /proc/uptime) $name: P $P, $RPM rpm, Ts $TS s, window $NAVG, tick-timing bound $D us, fault for $hold ms"
  candump -L vcan0 >bus_$name.log 2>/dev/null &
  dump=$!
  rwtacho wheel --can vcan0 --pulses-per-rev $P --rpm $RPM --theta-e 1 --seed 3 --duration 600 2>wheel_$name.err &
  wheel=$!
  wait_for bus_$name.log 101
  rwtacho fsw --can vcan0 --pulses-per-rev $P --ts $TS --window $NAVG --theta-e 1 --max-rpm $MAXRPM --max-accel $ACCEL --realtime --tick-timing-us $D \
    --summary fsw_$name.txt 2>fsw_$name.err &
  fsw=$!
  echo "$dump $wheel $fsw" >pids_$name
  wait_for bus_$name.log 202
  sleep "$(awk -v t="$TS" -v n=$NAVG 'BEGIN { print t * (n + 3) }')"   # the window fills with healthy samples
  effect "$2" "$3" "$(le16 "$hold")"
  sleep "$(awk -v t="$TS" 'BEGIN { print t * 8 }')"   # the fault persists long enough to latch (3 samples)
  effect 00 0000 0000
  sleep "$(awk -v t="$TS" 'BEGIN { print t * 2 }')"
  clear_fault
  sleep "$(awk -v t="$TS" 'BEGIN { print t * 3 }')"
  kill -TERM $fsw
  wait $fsw || fail "$name: fsw failed: $(cat fsw_$name.err)"
  stop $dump $wheel
  rwtacho record --decode bus_$name.log --boundaries received --out log_$name.csv || fail "$name: decode"
  # FSW_EVENT (0x082): code in byte 1 - 3 = fault_latched, 4 = fault_cleared
  latched=$(grep -c ' 082#..03' bus_$name.log || true)
  cleared=$(grep -c ' 082#..04' bus_$name.log || true)
  # the acknowledgement of the clear command (FSW_CMD_ACK 0x382: command 0x30, result 0)
  acked=$(grep -c ' 382#..3000' bus_$name.log || true)
  # flagged counts from the telemetry itself (status bit 3: below the band, bit 4: above); the
  # node's totals restart with the clear (it reconfigures the core)
  low=$(awk -F, '/^[0-9]/ { if (int($4 / 8) % 2) n++ } END { print n + 0 }' log_$name.csv)
  high=$(awk -F, '/^[0-9]/ { if (int($4 / 16) % 2) n++ } END { print n + 0 }' log_$name.csv)
  echo "$name: violations low=$low high=$high latched-events=$latched cleared-events=$cleared clear-acks=$acked; $(grep -E 'tick_timing|samples' fsw_$name.txt | tr '\n' ' ')"
  # the healthy band the node published just before the fault against the count the fault
  # leaves: the fault must be outside it (else this test, not the monitor, is wrong)
  verdict=$(awk -F, -v f="$7" -v n=$NAVG '/^[0-9]/ { k++; if (k == n + 2) { lo = $5; hi = $6; c = $2 } }
    END { x = c * (1 + f); printf "healthy band %d..%d before the fault, count %d; the fault gives about %d counts: %s\n", lo, hi, c, x,
      (x >= lo && x <= hi) ? "INSIDE" : "outside" }' log_$name.csv)
  echo "$name: $verdict"
  case $verdict in
    *INSIDE) fail "$name: the fault leaves the count inside the node's own band (Ts $TS s too short for the tick-timing bound $D us)" ;;
  esac
  if [ "$latched" -lt 1 ]; then
    awk -F, '/^[0-9]/ { print "  t " $1 " count " $2 " band " $5 ".." $6 " status " $4 }' log_$name.csv
    fail "$name: the monitor never latched a fault outside its own band (tick-timing bound $D us)"
  fi
  [ "$acked" -ge 1 ] || fail "$name: the clear command was not acknowledged"
  [ "$(kv fsw_$name.txt fault_latched)" -eq 0 ] || fail "$name: still latched after the clear"
  case $4 in
    low) [ "$low" -ge 3 ] || fail "$name: expected counts below the band" ;;
    high) [ "$high" -ge 3 ] || fail "$name: expected counts above the band" ;;
  esac
  # the latch is in the telemetry itself: status bit 5 (kFaultLatched) in TEL_STATUS
  awk -F, '/^[0-9]/ { if (int($4 / 32) % 2) n++ } END { exit n < 3 }' log_$name.csv || fail "$name: no latched status in telemetry"
}
# A run during which a tick went beyond the bound (the node flags it: a VM stall of hundreds of
# ms when the host is saturated) proves nothing either way; it is repeated once, and says so.
run_fault() {
  if (run_fault_once "$@"); then return 0; fi
  stop $(cat pids_$1 2>/dev/null)
  ex=$(kv fsw_$1.txt tick_timing_exceeded)
  [ "${ex:-0}" -gt 0 ] || fail "$1 failed"
  echo "$1: $ex tick(s) beyond the bound (max tick timing $(kv fsw_$1.txt max_tick_timing_us) us, flagged by the node): repeating the run once"
  (run_fault_once "$@") || { stop $(cat pids_$1 2>/dev/null); fail "$1 failed twice"; }
}
run_fault missed   01 0300 low 3000 18 -0.333   # one edge in 3 missed
run_fault spurious 02 0300 high 3000 18 0.333  # one extra edge every 3
# (P = 4: few pulses per second, so Ts = 0.4 s gives 80 counts a sample; the band's acceleration
# term, which grows with (P Ts)^2, is in fault_ts)
run_fault dead     03 0300 low 3000 4 -0.25 0.4  # pulse 3 of 4 never fires: a quarter of the count short
run_fault stuck    04 0000 low 3000 18 -1      # the counter stops
P=18; RPM=600

# A wheel that restarts (counter, uptime and sequence back to 0), then goes silent for 0.5 s.
candump -L vcan0 >bus_restart.log 2>/dev/null &
dump=$!
rwtacho wheel --can vcan0 --pulses-per-rev $P --rpm $RPM --duration 60 2>wheel_restart.err &
wheel=$!
wait_for bus_restart.log 101
rwtacho fsw --can vcan0 --pulses-per-rev $P --ts "$(ts_for "$D" 0.1)" --tick-timing-us $D --summary fsw_restart.txt 2>fsw_restart.err &
fsw=$!
wait_for bus_restart.log 202
sleep 1.5
effect 07 0000 0000
sleep 1
effect 06 0000 F401
sleep 1.5
kill -TERM $fsw
wait $fsw || fail "restart: fsw failed"
stop $dump $wheel
echo "restart: $(tr '\n' ' ' <fsw_restart.txt)"
[ "$(kv fsw_restart.txt wheel_restarts)" -ge 1 ] || fail "the wheel's restart was not detected"
grep -q ' 082#..06' bus_restart.log || fail "no wheel_restarted event"
grep -q ' 082#..05' bus_restart.log || fail "no wheel_silent event"
grep -q ' 082#..0B' bus_restart.log || fail "no wheel_back event after the silence"
