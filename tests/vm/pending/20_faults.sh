# Faults on real vcan: the wheel injects (by real cansend command frames) missed and spurious
# pulses, a dead pulse and a stuck counter; the flight node's monitor flags and latches each in
# telemetry and clears after CMD_FSW_CLEAR_FAULT. Then a restarting and a silent wheel.
set -e
. "$(dirname "$0")/../lib.inc"
P=18; RPM=600
# CMD_WHEEL_EFFECT (0x191): seq, effect, param (LE16), duration ms (LE16), 0, 0
effect() { cansend vcan0 "191#01$1$2$3"0000; }
clear_fault() { cansend vcan0 302#01C1; }
run_fault() {  # NAME EFFECT PARAM_LE16 DUR_LE16 low|high RPM
  name=$1; RPM=$6
  candump -L vcan0 >bus_$name.log 2>/dev/null &
  dump=$!
  rwtacho wheel --can vcan0 --pulses-per-rev $P --rpm $RPM --theta-e 1 --seed 3 --duration 60 2>wheel_$name.err &
  wheel=$!
  wait_for bus_$name.log 101
  rwtacho fsw --can vcan0 --pulses-per-rev $P --theta-e 1 --summary fsw_$name.txt 2>fsw_$name.err &
  fsw=$!
  wait_for bus_$name.log 202
  sleep 2.5           # the window fills with healthy samples
  effect "$2" "$3" "$4"
  sleep 1.5           # the fault persists (2 s) long enough to latch
  effect 00 0000 0000
  sleep 1.0
  clear_fault
  sleep 1.0
  kill -TERM $fsw
  wait $fsw || fail "$name: fsw failed: $(cat fsw_$name.err)"
  stop $dump $wheel
  rwtacho record --decode bus_$name.log --out log_$name.csv || fail "$name: decode"
  # FSW_EVENT (0x082): code in byte 1 - 3 = fault_latched, 4 = fault_cleared
  latched=$(grep -c ' 082#..03' bus_$name.log || true)
  cleared=$(grep -c ' 082#..04' bus_$name.log || true)
  # the acknowledgement of the clear command (FSW_CMD_ACK 0x382: command 0x30, result 0)
  acked=$(grep -c ' 382#..3000' bus_$name.log || true)
  # flagged counts from the telemetry itself (status bit 3: below the band, bit 4: above); the
  # node's totals restart with the clear (it reconfigures the core)
  low=$(awk -F, '/^[0-9]/ { if (int($4 / 8) % 2) n++ } END { print n + 0 }' log_$name.csv)
  high=$(awk -F, '/^[0-9]/ { if (int($4 / 16) % 2) n++ } END { print n + 0 }' log_$name.csv)
  echo "$name: violations low=$low high=$high latched-events=$latched cleared-events=$cleared clear-acks=$acked"
  [ "$latched" -ge 1 ] || fail "$name: the monitor never latched"
  [ "$acked" -ge 1 ] || fail "$name: the clear command was not acknowledged"
  [ "$(kv fsw_$name.txt fault_latched)" -eq 0 ] || fail "$name: still latched after the clear"
  case $5 in
    low) [ "$low" -ge 3 ] || fail "$name: expected counts below the band" ;;
    high) [ "$high" -ge 3 ] || fail "$name: expected counts above the band" ;;
  esac
  # the latch is in the telemetry itself: status bit 5 (kFaultLatched) in TEL_STATUS
  awk -F, '/^[0-9]/ { if (int($4 / 32) % 2) n++ } END { exit n < 3 }' log_$name.csv || fail "$name: no latched status in telemetry"
}
run_fault missed   01 0300 D007 low 600    # one edge in 3 missed for 2 s
run_fault spurious 02 0300 D007 high 600   # one extra edge every 3
run_fault dead     03 0500 D007 low 1800   # pulse 5 never fires: 3 pulses short per sample at 1800 rpm
run_fault stuck    04 0000 D007 low 600    # the counter stops for 2 s
RPM=600

# A wheel that restarts (counter, uptime and sequence back to 0), then goes silent for 0.5 s.
candump -L vcan0 >bus_restart.log 2>/dev/null &
dump=$!
rwtacho wheel --can vcan0 --pulses-per-rev $P --rpm $RPM --duration 60 2>wheel_restart.err &
wheel=$!
wait_for bus_restart.log 101
rwtacho fsw --can vcan0 --pulses-per-rev $P --summary fsw_restart.txt 2>fsw_restart.err &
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
