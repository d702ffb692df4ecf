# The flight node's own telemetry as the analysis input (the last clause of issue 9's end-to-end
# test), and the wheel's own frames as a capture of the tacho: two wheels, 613 and 437 rpm
# (P = 18, theta_e = 1 deg, with edge events), each on its own vcan with its own flight node
# (Ts = 0.02 s) and the real candump -L recording the bus; both pairs at once, so two speeds cost
# one run. The counter frames go every 10 ms: the counts are made exact from the edges' own
# times, so a stale total costs nothing, and the VM's one CPU then has room for both pairs and
# their SCHED_FIFO nodes (at 2 ms a wheel got to run 11 times a second at host load 10, and
# without SCHED_FIFO a node missed 415 of 1 800 ticks). Each node's telemetry is decoded with its
# boundaries on the wheel's clock (protocol
# version 4, TEL_EDGES: every kept count is exactly the pulses between two tick instants, whatever
# the node's latching delay) and handed to the host, where tests/vm/host/14_analyze_telemetry.sh
# must find the misplacement at both speeds (the raw candump logs go to the host: it decodes them
# itself, so a failing check can be replayed from what the bus carried). 1 800 ticks: the analysis prefers 17 fitted pulse
# offsets to one jitter sigma from about 1 300 exact counts on (docs/can-bench.md), and a loaded
# machine leaves some counts not exact; neither speed makes a sample a whole number of revolutions.
# 613 rpm, not 611: at 611 rpm a 20 ms sample holds 3.666 pulses and three of them 10.998, so the
# boundaries' phase against the pulses drifts 1.2 pulse spacings in 1 800 ticks, and how much of
# the misplacement a log shows (so whether BIC prefers the 17 offsets to one jitter sigma, which
# costs 16 ln N less) was left to the run's phase: a CI log of 1 792 exact counts named
# sampling_jitter first by 7.9 of delta BIC. At 613 rpm three samples hold 11.034 pulses: the phase
# sweeps 20 spacings, and 437 rpm's eight samples (20.976 pulses) 5.4; tests/can/
# check_vm14_evidence.sh checks both speeds of this file at phases where 611 rpm fell short.
# At 613 rpm, also:
#  - the wheel's frames (WHEEL_COUNTER, WHEEL_EDGES: the wheel-clock time of every counted edge)
#    decoded with `rwtacho record --decode --wheel` into a count log sampled every 5 ms of the
#    wheel's clock (the host decodes the raw log again), for tests/vm/host/12_analyze_wheel.sh (613 rpm, not 600: at 600 rpm a 5 ms grid
#    holds exactly 20 samples per revolution, and a pattern that repeats with the grid is a
#    once-per-revolution speed ripple to any analysis);
#  - the node runs the calibrated capture estimator (rwtacho fsw --estimator calibrated: the edge
#    events through the capture path, the wheel's clock as the capture timer; issue 11): its
#    telemetry must say the capture estimate is in force, the pattern learned, and the estimate
#    within the bound it claims of the wheel's 613 rpm.
set -e
. "$(dirname "$0")/lib.inc"
TICKS=1800
TS=0.02
dur=$(awk -v n=$TICKS -v t=$TS 'BEGIN { print n * t }')
# Both pairs for $TICKS ticks, recorded.
run_pairs() {
  dumps="" wheels="" nodes=""
  for pair in vcan2:613:21 vcan3:437:22; do
    ifc=${pair%%:*}; rest=${pair#*:}; prpm=${rest%%:*}; seed=${rest#*:}
    ip link add dev "$ifc" type vcan 2>/dev/null || true
    ip link set up "$ifc"
    # the telemetry (ids 0x2xx), with a receive buffer for a stall of seconds (-r); at 613 rpm also
    # the wheel's counter and edge frames for the first 13 s
    candump -r 4194304 -L "$ifc",200:700 >bus_$prpm.log 2>candump_$prpm.err &
    dumps="$dumps $!"
    if [ $prpm = 613 ]; then
      timeout 13 candump -r 4194304 -L "$ifc",101:7FF,121:7FF >wheel_bus.log 2>/dev/null &
      wheeldump=$!
    fi
    rwtacho wheel --can "$ifc" --pulses-per-rev 18 --rpm $prpm --theta-e 1 --seed $seed --edge-events \
      --counter-period-us 10000 --duration 600 2>wheel_$prpm.err &
    wheels="$wheels $!"
  done
  for pair in vcan2:613:calibrated vcan3:437:moving_average; do
    ifc=${pair%%:*}; rest=${pair#*:}; prpm=${rest%%:*}; est=${rest#*:}
    # the band is not what this test checks: the tick-timing bound is the largest the core takes
    rwtacho fsw --can "$ifc" --pulses-per-rev 18 --ts $TS --window 8 --theta-e 1 --max-rpm 6000 --estimator $est \
      --counter-period-us 10000 --tick-timing-us 10000 --realtime --duration "$dur" --summary fsw_$prpm.txt \
      2>fsw_$prpm.err &
    nodes="$nodes $!"
  done
  for p in $nodes; do wait "$p" || fail "a flight node failed: $(cat fsw_*.err)"; done
  stop $wheels
  # candump may lag seconds behind on a starved VM (its 4 MB socket buffer holds the rest): it is
  # stopped only once its log holds every set the node sent (at most 60 s more)
  for prpm in 613 437; do
    sent=$(kv fsw_$prpm.txt telemetry_sets_sent) i=0
    until [ "$(grep -c ' 202#' bus_$prpm.log)" -ge "${sent:-0}" ] || [ $i -ge 120 ]; do i=$((i + 1)); sleep 0.5; done
    [ $i = 0 ] || echo "$prpm rpm: candump caught up after about $((i / 2)) s"
  done
  stop $dumps
}
# the share (%) of the wheel's timer periods that passed while it was not running (the VM starved
# it: QEMU's one emulated CPU on a loaded host)
starved() { sed -n 's/.* \([0-9]*\) timer periods, \([0-9]*\) of them passed while.*/\2 \1/p' wheel_$1.err |
  awk '{ print ($2 > 0 ? int(100 * $1 / $2) : 0) }'; }
# Decodes both logs (each printed raw for the host first: the host decodes them again, so any
# failure, here or in a host check, replays there); short: the speeds with under 1 500 exact counts.
decode_all() {
  short=""
  for rpm in 613 437; do
    echo "wheel $rpm: $(cat wheel_$rpm.err)"
    echo "fsw $rpm: $(tr '\n' ' ' <fsw_$rpm.txt)"
    print_raw bus_$rpm.log bus_$rpm.log
    rwtacho record --decode bus_$rpm.log --out grid_$rpm.csv || fail "decoding the $rpm rpm telemetry"
    n=$(grep -c -v -e '^#' -e '^t,' grid_$rpm.csv)
    for k in can_boundaries can_telemetry_sets can_telemetry_sets_lost can_boundaries_exact can_samples_off_grid \
      can_counts_corrected can_wheel_clock_offset_us can_wheel_clock_rate_ppm; do
      printf '%s=%s ' $k "$(meta grid_$rpm.csv $k)"
    done
    echo "samples=$n"
    [ "$(meta grid_$rpm.csv can_boundaries)" = grid ] || fail "$rpm rpm: the log's counts are not on the wheel's clock"
    [ "$n" -ge 1500 ] || short="$short $rpm:$n"
  done
}
run_pairs
decode_all
# Too few exact counts: recorded once more, and the test says so, when the VM starved a wheel
# (over a quarter of its timer periods: its frames then come too late for the node to know the
# count at its ticks); the repeat asserts the same.
for s in $short; do
  if [ "$(starved ${s%%:*})" -gt 25 ]; then
    echo "${s%%:*} rpm: only ${s#*:} exact counts, and the VM starved the wheel ($(starved ${s%%:*}) % of its periods): recording both pairs once more"
    run_pairs
    decode_all
    break
  fi
done
for s in $short; do fail "${s%%:*} rpm: only ${s#*:} exact counts"; done
# the capture node (613 rpm): columns 3 avg_rpm, 4 status, 8 est_rpm, 9 est_uncertainty (pulses
# per period); status bit 22 the capture estimate in force, bit 25 the pattern learned. Decoded
# as received: every sample the node sent.
[ "$(kv fsw_613.txt edges_queued)" -gt 0 ] || fail "the capture path got no edges"
rwtacho record --decode bus_613.log --boundaries received --out cal.csv || fail "decoding the capture node's telemetry"
awk -F, -v rpm=613 -v p=18 -v ts=$TS '/^[0-9]/ { n++; st = $4 + 0; row[n] = $0; est[n] = $8; unc[n] = $9
    cap[n] = int(st / 4194304) % 2; learned[n] = int(st / 33554432) % 2 }
  END { for (i = int(n / 2) + 1; i <= n; i++) { checked++; claim = unc[i] * 60 / (p * ts); d = est[i] - rpm; if (d < 0) d = -d
      worst = d > worst ? d : worst; if (!cap[i] || !learned[i] || d > claim) { print "not held: " row[i]; miss++ } }
    printf "capture node: %d samples; last %d: capture estimate, learned and within its claim: %d (largest error %.4f rpm, claim %.4f rpm)\n", n, checked, checked - miss, worst, claim
    exit (n < 20 || miss > 0) }' cal.csv || fail "the capture estimator in the flight node"
# the wheel's own frames (the first 13 s of the run), on the wheel's clock
wait $wheeldump 2>/dev/null || true
print_raw wheel_bus.log wheel_bus.log
rwtacho record --decode wheel_bus.log --wheel --ts 0.005 --pulses-per-rev 18 --out wheel_clock.csv ||
  fail "decoding the wheel's frames"
n=$(grep -c -v -e '^#' -e '^t,' wheel_clock.csv)
for k in source wheel_frames wheel_edge_frames wheel_edges_of_lost_frames wheel_edges wheel_samples_interpolated; do
  printf '%s=%s ' $k "$(meta wheel_clock.csv $k)"
done
echo "samples=$n"
[ "$n" -ge 1800 ] || fail "only $n wheel-clock samples"
# every edge's time is on the bus (edge events: late ones lose nothing), unless candump's socket
# dropped frames: the samples whose boundary fell among edges of a lost frame (spread evenly) must
# be few, or the log says little about the misplacement
[ "$(meta wheel_clock.csv source)" = candump-wheel-edges ] || fail "the wheel log was not decoded from the edge events"
[ "$(meta wheel_clock.csv wheel_samples_interpolated)" -le $((n / 20)) ] || fail "over 5 % of the samples interpolated"
for i in 2 3; do ip link delete dev vcan$i 2>/dev/null || true; done
