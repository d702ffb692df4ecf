# The nodes on real vcan, without timing: a missing or down interface gives one error naming it
# and how to create it; rwtacho record writes exactly what the real candump -L writes (same
# kernel timestamps, same text), and rwtacho analyze names the problem in a log it cannot use.
set -e
. "$(dirname "$0")/lib.inc"
out=$(rwtacho fsw --can vcan9 --duration 0.1 2>&1) && fail "fsw on a missing interface succeeded"
echo "$out"
echo "$out" | grep -qF "vcan9: no such CAN interface (create a virtual one: ip link add dev vcan9 type vcan && ip link set up vcan9)" ||
  fail "no clear error for a missing interface"
ip link add dev vcan1 type vcan
out=$(rwtacho wheel --can vcan1 --rpm 10 --duration 0.1 2>&1) && fail "wheel on a down interface succeeded"
echo "$out"
echo "$out" | grep -qF "vcan1: the interface is down (bring it up: ip link set up vcan1)" || fail "no clear error for a down interface"
ip link del vcan1

rwtacho record --can vcan0 --out rec.log 2>rec.err &
rec=$!
candump -L vcan0 >dump.log &
dump=$!
i=0
until grep -q ' 100#' rec.log 2>/dev/null && grep -q ' 100#' dump.log 2>/dev/null; do
  i=$((i + 1)); [ $i -le 120 ] || fail "recorder or candump never started"
  cansend vcan0 100#00; sleep 0.5
done
cansend vcan0 123#DEADBEEF
cansend vcan0 1FFFFFFF#0011223344556677
cansend vcan0 7FF#R
cansend vcan0 202#
sleep 1
stop $rec $dump
grep -v ' 100#' rec.log >rec.cmp
grep -v ' 100#' dump.log >dump.cmp
cat rec.cmp
[ "$(wc -l <rec.cmp)" -eq 4 ] || fail "the recorder missed frames"
cmp rec.cmp dump.cmp || fail "rwtacho record and candump -L differ"
out=$(rwtacho analyze rec.log 2>&1) && fail "analyze accepted a log without telemetry"
echo "$out" | grep -q "no complete flight-node telemetry set" || fail "analyze did not say what the log lacks"
