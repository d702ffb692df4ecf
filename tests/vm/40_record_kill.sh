# rwtacho record killed and stopped, on real vcan (issue 12): killed with SIGKILL at varied
# instants under steady traffic, the log holds whole candump -L lines only and reads up to its
# last line; SIGINT and SIGTERM stop it with exit 0 after every frame it counted is in the file;
# a file size limit (full disk) mid-run leaves whole lines only, the count said, exit 1.
# Prints "record-kill: ..." lines with the figures (docs/reliability.md).
set -e
. "$(dirname "$0")/lib.inc"
line_re='^\([0-9]+\.[0-9]{6}\) vcan0 [0-9A-F]{3}([0-9A-F]{5})?#([0-9A-F]{2})*$'
# whole FILE: every line a candump -L line and the file ends with a newline (or is empty)
whole() {
  [ ! -s "$1" ] || [ "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n' ] || fail "$1 ends in a cut line: $(tail -c 60 "$1")"
  bad=$(grep -Evc "$line_re" "$1" || true)
  [ "$bad" -eq 0 ] || fail "$1 has $bad lines that are not candump -L lines: $(grep -Ev "$line_re" "$1" | head -n 2)"
}
# steady traffic: the flight node's telemetry and config, and a counting frame every 2 ms
rwtacho fsw --can vcan0 2>fsw.err &
fsw=$!
cangen vcan0 -g 2 -I 555 -L 8 -D i >/dev/null 2>&1 &
gen=$!
kills=0; lines_total=0
for delay in 0.05 0.13 0.31 0.52 0.77 1.03 1.41 2.2; do
  rm -f k.log  # wait_for must see this run's frames, not the last run's
  rwtacho record --can vcan0 --out k.log 2>k.err &
  rec=$!
  wait_for k.log 555
  sleep $delay
  kill -KILL $rec
  wait $rec 2>/dev/null || true
  whole k.log
  n=$(wc -l <k.log)
  # the decoder takes what there is: a log, or a whole-log problem (too short for a set), never a bad line
  if ! rwtacho record --decode k.log --boundaries received --out k.csv 2>dec.err; then
    grep -q "k.log:[0-9]*:" dec.err && fail "a killed recording has a bad line: $(cat dec.err)"
  fi
  kills=$((kills + 1)); lines_total=$((lines_total + n))
  echo "record-kill: SIGKILL after ${delay} s: $n whole lines, 0 cut"
done
for sig in INT TERM; do
  rm -f s.log
  rwtacho record --can vcan0 --out s.log 2>s.err &
  rec=$!
  wait_for s.log 555
  sleep 0.4
  kill -$sig $rec
  wait $rec || fail "record exited $? on SIG$sig: $(cat s.err)"
  whole s.log
  said=$(sed -n 's/^rwtacho record: \([0-9]*\) frames written.*/\1/p' s.err)
  [ "$said" = "$(wc -l <s.log)" ] || fail "SIG$sig: the recorder said '$said' frames, the file has $(wc -l <s.log)"
  echo "record-kill: SIG$sig: exit 0, $said frames written, $said lines in the file"
done
# a full disk: a file size limit of 8 blocks (ulimit -f; 4 or 8 KiB) reached mid-run
(ulimit -f 8 && exec rwtacho record --can vcan0 --out d.log) 2>d.err && fail "record succeeded past the size limit"
cat d.err
grep -q "writing d.log failed" d.err || fail "no error naming the file at the size limit"
whole d.log
kept=$(sed -n 's/.*; the \([0-9]*\) complete lines before are kept/\1/p' d.err)
[ "$kept" = "$(wc -l <d.log)" ] || fail "full disk: the recorder said '$kept' lines kept, the file has $(wc -l <d.log)"
echo "record-kill: size limit: exit 1, $kept whole lines kept ($(wc -c <d.log) bytes), 0 cut"
stop $gen $fsw
echo "record-kill: $kills SIGKILLs, $lines_total lines recorded, 0 bytes of cut lines"
