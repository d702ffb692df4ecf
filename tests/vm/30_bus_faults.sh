# The bus misbehaving, on real vcan: bad frames (wrong DLC, unknown id, remote, extended),
# wheel sequence gaps, duplicates and reordering, a refused reconfiguration answered with its
# reason, a frame flood that makes the kernel drop at the node's socket (counted through
# SO_RXQ_OVFL, not hidden), and the interface going down and up (survived). Never a crash.
set -e
. "$(dirname "$0")/lib.inc"
rwtacho record --can vcan0 --out bus.log 2>record.err &
rec=$!
rwtacho fsw --can vcan0 --summary fsw.txt 2>fsw.err &
fsw=$!
wait_for bus.log 202
# wheel counter frames by hand (seq, count LE32, time LE24): 0, 1, 5 (3 lost), 5 again, 4 late
for f in 00 01 05 05 04; do cansend vcan0 101#${f}0A000000000000; done
cansend vcan0 101#0102            # wrong DLC
cansend vcan0 7AB#00              # unknown id
cansend vcan0 101#R               # remote frame
cansend vcan0 12345678#00         # extended id
cansend vcan0 312#010000A08601120A  # CMD_FSW_CONFIGURE: P = 0, Ts 100 ms, Navg 18, 1 deg -> refused
sleep 0.5
# a flood while the flight node is stalled (SIGSTOP: a task that cannot run), so its socket's
# receive queue overflows whatever the scheduler does: 20000 frames from cangen without gaps
kill -STOP $fsw
cangen vcan0 -g 0 -I 555 -L 8 -D i -n 20000 || true
kill -CONT $fsw
sleep 0.5
# the kernel reports a socket's drop count with the next frame queued after the drops
for i in 1 2 3; do cansend vcan0 7AC#00; done
sleep 0.3
ip link set down vcan0
sleep 0.5
ip link set up vcan0
sleep 1
kill -TERM $fsw
wait $fsw || fail "fsw did not survive: $(cat fsw.err)"
sleep 0.3
stop $rec
echo "fsw: $(tr '\n' ' ' <fsw.txt)"
echo "record: $(cat record.err)"
[ "$(kv fsw.txt bad_frames)" -ge 4 ] || fail "bad frames not counted"
[ "$(kv fsw.txt wheel_frames_lost)" -eq 3 ] || fail "wheel sequence gap: expected 3 lost"
[ "$(kv fsw.txt wheel_frames_disordered)" -eq 2 ] || fail "expected 1 duplicate + 1 late wheel frame"
[ "$(kv fsw.txt down_events)" -ge 1 ] || fail "the interface going down was not seen"
# the refusal: FSW_CMD_ACK (0x382) for command 0x31 with result 16 + PulsesPerRevOutOfRange (1) = 0x11
grep -q ' 382#..3111' bus.log || fail "no refusal with its reason"
drops=$(kv fsw.txt rx_dropped)
echo "flood: the kernel dropped $drops frames at the flight node's socket"
[ "$drops" -gt 0 ] || fail "a flood without socket drops (SO_RXQ_OVFL not read?)"
# the drop is in the telemetry too: the last TEL_COUNTERS (0x242) rx_dropped (bytes 3-4)
rwtacho record --decode bus.log --boundaries received --out log.csv
[ "$(meta log.csv fsw_rx_dropped)" -gt 0 ] || fail "socket drops missing from the telemetry"
# telemetry kept flowing through the down/up (5 s at 10 sets/s, less the half second down)
after=$(awk '/ 202#/ { n++ } END { print n + 0 }' bus.log)
[ "$after" -ge 20 ] || fail "telemetry stopped ($after sets)"
