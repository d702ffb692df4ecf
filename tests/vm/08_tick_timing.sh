# Measures the tick timing this machine gives the flight node, for the tests after it in this
# boot: how far the instant of the counter the sampling tick latches (the kernel receive time of
# the last wheel frame, plus one counter period) is from the tick's nominal instant, measured by
# the node at every tick (rwtacho fsw --summary: max_tick_timing_us, tick_timing_p50/p99_us).
# In QEMU software emulation on a shared machine the whole guest stalls when the host runs
# something else, and the wheel's frames stall with it. The bound the tests configure
# (--tick-timing-us) is 1.5 x the largest timing seen here, at least 3 ms (the fsw default:
# counter period + 2 ms); the margin covers the load changing between this and the next tests,
# and a tick beyond the bound is still flagged by the node (node_flags bit 10) and counted.
set -e
. "$(dirname "$0")/lib.inc"
rwtacho wheel --can vcan0 --pulses-per-rev 18 --rpm 3000 --theta-e 1 --seed 7 --duration 60 2>wheel.err &
wheel=$!
candump -L vcan0,101:7FF >bus.log &
dump=$!
wait_for bus.log 101
# the bound wide open (Ts/2): every timing is measured, whatever the bound (it only sets flags)
rwtacho fsw --can vcan0 --pulses-per-rev 18 --ts 0.1 --window 18 --theta-e 1 --realtime --tick-timing-us 50000 \
  --duration 4 --summary fsw.txt 2>fsw.err || fail "fsw: $(cat fsw.err)"
stop $wheel $dump
echo "fsw: $(tr '\n' ' ' <fsw.txt)"
[ "$(kv fsw.txt samples)" -ge 20 ] || fail "only $(kv fsw.txt samples) samples in 4 s"
max=$(kv fsw.txt max_tick_timing_us)
d=$(awk -v m="$max" 'BEGIN { d = int(1.5 * m / 1000 + 0.999) * 1000; if (d < 3000) d = 3000; print d }')
# the longest sampling period the node accepts is 2 s: a bound beyond 1 s leaves nothing to test
[ "$d" -le 1000000 ] || fail "tick timing up to $max us: the guest is too starved to test anything"
echo "$d" >/tmp/rwtacho-tick-timing-us
echo "tick timing: p50 $(kv fsw.txt tick_timing_p50_us) us, p99 $(kv fsw.txt tick_timing_p99_us) us, max $max us (timer lateness up to $(kv fsw.txt max_tick_late_us) us) -> the tests' bound: $d us"
