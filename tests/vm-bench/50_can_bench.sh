# The CAN benchmark (scripts/can-bench.sh runs it in the test VM; not a test: it prints figures).
# 1. The highest wheel rate the flight node sustains without loss: the wheel at P = 30 and
#    rising speed, its counter frames at 1, 2, 5 and 10 kHz; per run the frames the wheel sent,
#    the ones the flight node lost (sequence gaps) or its socket dropped (SO_RXQ_OVFL), the
#    telemetry sets sent against those candump recorded, and the monitor's violations.
#    The simulated wheel is itself a process in the same emulated CPU and may not reach the rate
#    asked; so
# 2. the flight node's own frame-rate capacity: the real can-utils cangen plays a counter board
#    (id 0x101, DLC 8, incrementing payload: byte 0 is a proper rolling sequence number, bytes 1-4
#    a rising total) at a fixed gap, 1 ms down to none, and the node counts what it lost.
# 3. Edge-to-telemetry latency: for each telemetry set, the time on the bus (candump's kernel
#    timestamps) from the first WHEEL_COUNTER frame carrying the total the node latched to the
#    set's TEL_SAMPLE frame. With edges in every counter frame this is the latency of the last
#    counted edge, less the under-one-counter-period from the edge to its frame.
. "$(dirname "$0")/lib.inc"
P=30; TS=0.1; NAVG=18; DUR=${RWTACHO_BENCH_SECONDS:-6}
echo "BENCH machine: $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), kernel $(uname -r), $(grep -c ^processor /proc/cpuinfo) vCPU in QEMU TCG, clocksource $(cat /sys/devices/system/clocksource/clocksource0/current_clocksource 2>/dev/null)"
# per_frame CPU_US FRAMES: the node's CPU time per received frame (all its work included)
per_frame() { awk -v c="$1" -v n="$2" 'BEGIN { if (n > 0) printf "%d us/frame", c / n; else print "-" }'; }
run() {  # RPM COUNTER_PERIOD_US [WHEEL_FLAGS]
  rpm=$1; per=$2; extra=${3:-}; tag=${rpm}_$per${extra:+_ev}
  candump -L vcan0 >bus_$tag.log 2>/dev/null &
  dump=$!
  rwtacho wheel --can vcan0 --pulses-per-rev $P --rpm $rpm --counter-period-us $per $extra --duration 600 2>wheel_$tag.err &
  wheel=$!
  wait_for bus_$tag.log 101
  rwtacho fsw --can vcan0 --pulses-per-rev $P --ts $TS --window $NAVG --max-rpm 30000 --counter-period-us $per \
    --tick-timing-us 50000 --realtime --duration $DUR --summary fsw_$tag.txt 2>/dev/null
  sleep 0.2
  stop $wheel $dump
  wsent=$(awk '/ 101#/ { n++ } END { print n + 0 }' bus_$tag.log)
  tel=$(awk '/ 202#/ { n++ } END { print n + 0 }' bus_$tag.log)
  # latency: wheel totals (WHEEL_COUNTER bytes 1-4, LE) with the first time each was on the bus;
  # the node's latched total advances by each sample's mcnt (TEL_SAMPLE bytes 5-7, LE), from the
  # last total on the bus before the first set
  lat=$(awk '
    function hex(s,  i, v) { v = 0; for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789ABCDEF", substr(s, i, 1)) - 1; return v }
    function le32(d) { return hex(substr(d, 9, 2) substr(d, 7, 2) substr(d, 5, 2) substr(d, 3, 2)) }
    function le24at5(d) { return hex(substr(d, 15, 2) substr(d, 13, 2) substr(d, 11, 2)) }
    { t = substr($1, 2, length($1) - 2) + 0; split($3, a, "#") }
    a[1] == "101" { c = le32(a[2]); if (!(c in first)) first[c] = t; last = c; next }
    a[1] == "202" { k++
      if (k == 1) { total = last; next }
      total += le24at5(a[2])
      if (total in first) { d = (t - first[total]) * 1e6; lats[++nl] = d } else miss++ }
    END { if (nl == 0) { print "none"; exit }
      for (i = 1; i <= nl; i++) for (j = i + 1; j <= nl; j++) if (lats[j] < lats[i]) { x = lats[i]; lats[i] = lats[j]; lats[j] = x }
      printf "p50 %d us, p99 %d us, max %d us over %d sets (%d totals not found)", lats[int(nl * 0.5) + 1], lats[int(nl * 0.99) + 1 > nl ? nl : int(nl * 0.99) + 1], lats[nl], nl, miss + 0 }' bus_$tag.log)
  echo "BENCH rpm=$rpm P=$P edges/s=$((rpm * P / 60)) counter_hz=$((1000000 / per)) wheel_frames_on_bus=$wsent ($((wsent / DUR))/s)" \
    "lost=$(kv fsw_$tag.txt wheel_frames_lost) rx_dropped=$(kv fsw_$tag.txt rx_dropped) disordered=$(kv fsw_$tag.txt wheel_frames_disordered)" \
    "tel_sent=$(kv fsw_$tag.txt telemetry_sets_sent) tel_on_bus=$tel violations=$(( $(kv fsw_$tag.txt violations_low) + $(kv fsw_$tag.txt violations_high) ))" \
    "tick_timing_max_us=$(kv fsw_$tag.txt max_tick_timing_us) tick_late_max_us=$(kv fsw_$tag.txt max_tick_late_us)" \
    "fsw_rx_frames=$(kv fsw_$tag.txt rx_frames) fsw_cpu_us=$(kv fsw_$tag.txt cpu_us) ($(per_frame "$(kv fsw_$tag.txt cpu_us)" "$(kv fsw_$tag.txt rx_frames)"))" \
    "edge_frames=$(kv fsw_$tag.txt edge_frames) edges_queued=$(kv fsw_$tag.txt edges_queued) ${extra:+edge events}"
  echo "BENCH wheel rpm=$rpm counter_hz=$((1000000 / per)) $extra: $(cat wheel_$tag.err)"
  echo "BENCH latency rpm=$rpm counter_hz=$((1000000 / per)): counter frame -> TEL_SAMPLE $lat"
}
for spec in 6000:1000 24000:1000 6000:500 6000:100; do
  run "${spec%%:*}" "${spec##*:}"
done
# edge events: 3000 edges/s (6000 rpm, P = 30), each edge's own time in WHEEL_EDGES frames
run 6000 1000 --edge-events
N=3000
for gap in 1 0.2 0; do
  candump -L vcan0,101:7FF >gen_$gap.log 2>/dev/null &
  dump=$!
  rwtacho fsw --can vcan0 --pulses-per-rev $P --ts $TS --window $NAVG --max-rpm 30000 --tick-timing-us 50000 \
    --realtime --summary fsw_gen_$gap.txt 2>/dev/null &
  fsw=$!
  sleep 1
  start=$(cut -d' ' -f1 /proc/uptime)
  cangen vcan0 -I 101 -L 8 -D i -g $gap -p 100 -n $N 2>/dev/null || true
  end=$(cut -d' ' -f1 /proc/uptime)
  sleep 0.5
  stop $fsw $dump
  on=$(wc -l <gen_$gap.log)
  echo "BENCH cangen gap=${gap}ms frames=$N in $(awk -v a=$start -v b=$end -v n=$N 'BEGIN { printf "%.2f s (%d/s)", b - a, n / (b - a) }')" \
    "recorded_by_candump=$on fsw_rx_frames=$(kv fsw_gen_$gap.txt rx_frames) lost=$(kv fsw_gen_$gap.txt wheel_frames_lost)" \
    "rx_dropped=$(kv fsw_gen_$gap.txt rx_dropped) disordered=$(kv fsw_gen_$gap.txt wheel_frames_disordered)" \
    "tel_sent=$(kv fsw_gen_$gap.txt telemetry_sets_sent) tick_timing_max_us=$(kv fsw_gen_$gap.txt max_tick_timing_us)" \
    "fsw_cpu_us=$(kv fsw_gen_$gap.txt cpu_us) ($(per_frame "$(kv fsw_gen_$gap.txt cpu_us)" "$(kv fsw_gen_$gap.txt rx_frames)"))"
done
