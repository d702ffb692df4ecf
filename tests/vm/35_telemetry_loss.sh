# Telemetry damaged on its way, on real vcan: a recorded flight-node log is edited (one set loses
# its TEL_BAND frame: a truncated multi-frame set; a whole later set is removed: a sequence gap; a
# telemetry frame with a wrong DLC and one unknown id are added) and replayed onto vcan0 with the
# real can-utils canplayer, recorded again by rwtacho record, and decoded: each damage is
# counted (truncated 1, lost 2: the truncated set and the removed one), the rest decodes intact.
set -e
. "$(dirname "$0")/lib.inc"
D=$(tick_timing_us)
TS=$(ts_for "$D" 0.1)
candump -L vcan0 >orig.log 2>/dev/null &
dump=$!
rwtacho wheel --can vcan0 --rpm 600 --duration 600 2>/dev/null &
wheel=$!
wait_for orig.log 101
rwtacho fsw --can vcan0 --ts "$TS" --tick-timing-us "$D" --duration "$(awk -v t="$TS" 'BEGIN { print 16 * t }')" \
  --summary fsw.txt 2>fsw.err || fail "fsw: $(cat fsw.err)"
sleep 0.2
stop $wheel $dump
# telemetry only (no wheel frames: a shorter replay), then the damage
grep -v -E ' 1[0-9A-F]{2}#' orig.log >tel.log
n=$(grep -c ' 202#' tel.log)
[ "$n" -ge 12 ] || fail "only $n telemetry sets recorded"
s5=$(grep ' 202#' tel.log | sed -n 5p | sed 's/.*#\(..\).*/\1/')
s9=$(grep ' 202#' tel.log | sed -n 9p | sed 's/.*#\(..\).*/\1/')
awk -v a="$s5" -v b="$s9" '
  { split($3, f, "#"); id = f[1]; seq = substr(f[2], 1, 2) }
  id == "222" && seq == a { next }                              # set 5 loses TEL_BAND
  id ~ /^2[0-7AB]2$/ && seq == b { next }                       # set 9 is gone (TEL_SAMPLE..TEL_EDGES)
  { print }
  id == "242" && seq == a { print $1 " " $2 " 212#" a "01"      # a TEL_SPEED with DLC 2
                            print $1 " " $2 " 7AB#00" }' tel.log >damaged.log
rwtacho record --can vcan0 --out replay.log 2>record.err &
rec=$!
# the recorder is up once it records a frame of ours
i=0
until grep -q ' 7AD#' replay.log 2>/dev/null; do
  i=$((i + 1)); [ $i -le 60 ] || fail "the recorder never started"; cansend vcan0 7AD#00; sleep 0.3
done
canplayer -I damaged.log || fail "canplayer failed"
sleep 0.5
stop $rec
rwtacho record --decode replay.log --boundaries received --out replay.csv || fail "decoding the replayed log failed"
for k in can_telemetry_sets can_telemetry_sets_lost can_telemetry_sets_truncated can_wrong_dlc can_other_frames; do
  printf '%s=%s ' $k "$(meta replay.csv $k)"
done
echo "(of $n sets sent)"
[ "$(meta replay.csv can_telemetry_sets)" -eq $((n - 2)) ] || fail "expected $((n - 2)) complete sets"
[ "$(meta replay.csv can_telemetry_sets_truncated)" -eq 1 ] || fail "the truncated set was not counted"
[ "$(meta replay.csv can_telemetry_sets_lost)" -eq 2 ] || fail "expected 2 sets lost (truncated + removed)"
[ "$(meta replay.csv can_wrong_dlc)" -ge 1 ] || fail "the wrong-DLC telemetry frame was not counted"
[ "$(meta replay.csv can_other_frames)" -ge 1 ] || fail "the unknown id was not counted"
