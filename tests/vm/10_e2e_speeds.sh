# End to end on real vcan: rwtacho wheel -> vcan0 -> rwtacho fsw -> telemetry -> the real
# can-utils candump -L -> rwtacho record --decode (the count log). At several speeds with
# theta_e = 1 deg: every count stays in the monitor's band, no telemetry set is lost
# unaccounted, and the averaged speed matches the simulated wheel within the bound. The flight
# node's tick-timing bound is the one 08_tick_timing.sh measured in this boot (and Ts the
# shortest period whose Ts/2 holds it). The analysis of the node's telemetry is 14_telemetry_grid.sh's.
set -e
. "$(dirname "$0")/lib.inc"
P=18; NAVG=8; THETA=1
D=$(tick_timing_us)
TS=$(ts_for "$D" 0.1)
echo "tick-timing bound $D us, Ts $TS s"
run_speed_once() {  # RPM
  rpm=$1
  candump -L vcan0 >bus_$rpm.log 2>candump_$rpm.err &
  dump=$!
  rwtacho wheel --can vcan0 --pulses-per-rev $P --rpm $rpm --theta-e $THETA --seed 7 --duration 600 2>wheel_$rpm.err &
  wheel=$!
  echo "$dump $wheel" >pids_$rpm
  wait_for bus_$rpm.log 101
  dur=$(awk -v t=$TS -v n=$NAVG 'BEGIN { print t * (n + 14) }')
  rwtacho fsw --can vcan0 --pulses-per-rev $P --ts $TS --window $NAVG --theta-e $THETA --max-rpm 6000 --realtime \
    --tick-timing-us $D --duration $dur --summary fsw_$rpm.txt 2>fsw_$rpm.err || fail "fsw at $rpm rpm: $(cat fsw_$rpm.err)"
  sleep 0.2
  stop $dump $wheel
  rwtacho record --decode bus_$rpm.log --boundaries received --out log_$rpm.csv || fail "decode at $rpm rpm"
  sent=$(kv fsw_$rpm.txt telemetry_sets_sent)
  got=$(meta log_$rpm.csv can_telemetry_sets)
  lost=$(meta log_$rpm.csv can_telemetry_sets_lost)
  trunc=$(meta log_$rpm.csv can_telemetry_sets_truncated)
  echo "wheel: $(cat wheel_$rpm.err)"
  echo "rpm=$rpm sent=$sent recorded=$got lost=$lost truncated=$trunc $(tr '\n' ' ' <fsw_$rpm.txt)"
  [ "$sent" -ge $((NAVG + 8)) ] || fail "$rpm rpm: only $sent telemetry sets"
  [ "$got" -eq "$sent" ] && [ "$lost" -eq 0 ] && [ "$trunc" -eq 0 ] || fail "$rpm rpm: telemetry lost unaccounted"
  [ "$(kv fsw_$rpm.txt rx_dropped)" -eq 0 ] || fail "$rpm rpm: the flight node's socket dropped frames"
  [ "$(kv fsw_$rpm.txt bad_frames)" -eq 0 ] || fail "$rpm rpm: bad frames on a clean bus"
  # with every tick within the bound the monitor must not flag the healthy wheel at all (a tick
  # beyond it, flagged by the node, is outside what the band covers: checked per sample below)
  if [ "$(kv fsw_$rpm.txt tick_timing_exceeded)" -eq 0 ]; then
    [ "$(kv fsw_$rpm.txt violations_low)" -eq 0 ] && [ "$(kv fsw_$rpm.txt violations_high)" -eq 0 ] ||
      fail "$rpm rpm: the monitor flagged a healthy wheel"
  fi
  # every sample against the band; a sample whose boundary (this tick or the one before) missed
  # the tick-timing bound is flagged by the node (node_flags bit 10): the band does not cover it,
  # so it is counted apart (and must not be more than half of them)
  awk -F, -v rpm=$rpm -v p=$P -v ts=$TS -v navg=$NAVG -v th=$THETA -v tt="$(kv fsw_$rpm.txt max_tick_timing_us)" '
    /^#/ || /^t,/ { next }
    { n++; st = $4 + 0; avg[n] = $3; late = int($7 / 1024) % 2
      if (late || prevLate) { skipped++ } else if (int(st / 8) % 2 || int(st / 16) % 2) { bad++; print "out of band: " $0 }
      else { inband++ }
      prevLate = late }
    END {
      # the moving average over a full window against the truth (the window sums counts, so only
      # its two boundary instants matter, each off by at most the largest tick timing seen):
      # one count of resolution (eq 16) plus theta_e at both window ends plus the tick timing
      res = 60 / (p * navg * ts)
      bound = res * (1 + 2 * th * p / 360) + rpm * 2 * tt * 1e-6 / (navg * ts)
      checked = 0; paper = res * (1 + 2 * th * p / 360)  # the paper'"'"'s bound alone (eqs 16, 31)
      for (i = navg + 2; i <= n; i++) { d = avg[i] - rpm; if (d < 0) d = -d; worst = d > worst ? d : worst
        if (d <= paper) inpaper++
        if (d > bound) { print "avg " avg[i] " vs " rpm " (bound " bound ")"; badavg++ } checked++ }
      printf "%d samples: %d in band, %d out, %d with the tick timing exceeded (not checked); %d averages within %.3f rpm of the truth (largest error %.3f rpm); %d of them within the paper'"'"'s bound alone, %.3f rpm\n", n, inband, bad, skipped, checked, bound, worst, inpaper, paper
      if (bad + badavg != 0 || checked < 5 || 2 * skipped > n) exit 1 }' log_$rpm.csv || fail "$rpm rpm: band or speed"
}
# A run in which the node flagged ticks beyond the bound 08 measured (the host's load rose since:
# more than half the samples flagged fails the band check above) proves nothing either way; it
# is repeated once, and says so (as 20_faults does). The repeat asserts the same.
run_speed() {
  if (run_speed_once "$1"); then return 0; fi
  stop $(cat pids_$1 2>/dev/null)
  ex=$(kv fsw_$1.txt tick_timing_exceeded)
  [ "${ex:-0}" -gt 0 ] || fail "$1 rpm failed"
  echo "$1 rpm: $ex tick(s) beyond the bound (max tick timing $(kv fsw_$1.txt max_tick_timing_us) us, flagged by the node): repeating the run once"
  (run_speed_once "$1") || { stop $(cat pids_$1 2>/dev/null); fail "$1 rpm failed twice"; }
}
for rpm in 60 600 3000; do run_speed $rpm; done
