# The wheel's own frames as the analysis input: rwtacho wheel (P = 18, theta_e = 1 deg, with its
# edge events: the wheel-clock time of every counted edge) on vcan0, recorded by the real
# candump -L, decoded with `rwtacho record --decode --wheel` into a count log sampled every 5 ms
# of the wheel's clock, and handed to the host, where tests/vm/host/12_analyze_wheel.sh must find the
# misplacement. The flight node's tick timing (several degrees of wheel angle in the VM) plays no
# part in these counts. 611 rpm, not 600: at 600 rpm a 5 ms grid holds exactly 20 samples per
# revolution, and a pattern that repeats with the grid is a once-per-revolution speed ripple to
# any analysis (aliasing, not the node).
# Then, with the same wheel running, the flight node with the calibrated capture estimator
# (rwtacho fsw --estimator calibrated: the edge events through the capture path, the wheel's clock
# as the capture timer; issue 11): its telemetry must say the capture estimate is in force, the
# pattern learned, and the estimate within the bound it claims of the wheel's 611 rpm.
set -e
. "$(dirname "$0")/lib.inc"
candump -L vcan0,101:7FF,121:7FF >wheel_bus.log 2>candump_wheel.err &
dump=$!
rwtacho wheel --can vcan0 --pulses-per-rev 18 --rpm 611 --theta-e 1 --seed 11 --edge-events --duration 600 2>wheel_clock.err &
wheel=$!
# until the recording spans 11 s (candump's receive times; the wheel's frames carry its own clock)
span() { awk 'NR == 1 { a = substr($1, 2) + 0 } { b = substr($1, 2) + 0 } END { print int(b - a) }' wheel_bus.log; }
i=0
until [ "$(span)" -ge 11 ]; do
  i=$((i + 1)); [ $i -le 240 ] || fail "the recording did not reach 11 s in 120 s"
  sleep 0.5
done
stop $dump
candump -L vcan0,200:700 >cal.log 2>/dev/null &
caldump=$!
rwtacho fsw --can vcan0 --pulses-per-rev 18 --ts 0.1 --window 8 --theta-e 1 --max-rpm 6000 --estimator calibrated \
  --tick-timing-us "$(tick_timing_us)" --duration 4 --summary fsw_cal.txt 2>fsw_cal.err || fail "fsw --estimator calibrated: $(cat fsw_cal.err)"
sleep 0.2
stop $wheel $caldump
echo "wheel: $(cat wheel_clock.err)"
echo "fsw --estimator calibrated: $(tr '\n' ' ' <fsw_cal.txt)"
[ "$(kv fsw_cal.txt edges_queued)" -gt 0 ] || fail "the capture path got no edges"
rwtacho record --decode cal.log --out cal.csv || fail "decoding the capture node's telemetry"
# columns: 3 avg_rpm, 4 status, 8 est_rpm, 9 est_uncertainty (pulses per period); status bit 22
# the capture estimate in force, bit 25 the pattern learned, bits 3/4 out of the band
awk -F, -v rpm=611 -v p=18 -v ts=0.1 '/^[0-9]/ { n++; st = $4 + 0; row[n] = $0; est[n] = $8; unc[n] = $9
    cap[n] = int(st / 4194304) % 2; learned[n] = int(st / 33554432) % 2; bad += int(st / 8) % 2 + int(st / 16) % 2 }
  END { for (i = int(n / 2) + 1; i <= n; i++) { checked++; claim = unc[i] * 60 / (p * ts); d = est[i] - rpm; if (d < 0) d = -d
      worst = d > worst ? d : worst; if (!cap[i] || !learned[i] || d > claim) { print "not held: " row[i]; miss++ } }
    printf "capture node: %d samples, %d out of band; last %d: capture estimate, learned and within its claim: %d (largest error %.4f rpm, claim %.4f rpm)\n", n, bad, checked, checked - miss, worst, claim
    exit (n < 20 || bad > 0 || miss > 0) }' cal.csv || fail "the capture estimator in the flight node"
rwtacho record --decode wheel_bus.log --wheel --ts 0.005 --pulses-per-rev 18 --out wheel_clock.csv ||
  fail "decoding the wheel's frames"
n=$(grep -c -v -e '^#' -e '^t,' wheel_clock.csv)
for k in source wheel_frames wheel_edge_frames wheel_edges_of_lost_frames wheel_edges wheel_samples_interpolated; do printf '%s=%s ' $k "$(meta wheel_clock.csv $k)"; done
echo "samples=$n"
[ "$n" -ge 1800 ] || fail "only $n samples"
# every edge's time is on the bus (edge events: late ones lose nothing), unless candump's socket
# dropped frames: the samples whose boundary fell among edges of a lost frame (spread evenly) must
# be few, or the log says little about the misplacement
[ "$(meta wheel_clock.csv source)" = candump-wheel-edges ] || fail "the log was not decoded from the edge events"
[ "$(meta wheel_clock.csv wheel_samples_interpolated)" -le $((n / 20)) ] || fail "over 5 % of the samples interpolated"
print_file wheel_clock.csv wheel_clock.csv
