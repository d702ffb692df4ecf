#!/usr/bin/env bash
# Counts the instructions an emulated Cortex-M executes from measureBegin() to measureEnd() in a
# bare-metal image (tests/bench/target/step_cost.cpp). QEMU 7.2 here has no TCG plugins, so:
#   default  QEMU translates one instruction per block (-singlestep) and logs every block it
#            executes (-d exec,nochain); the count is the log lines from the first marker's
#            address to the second's. Deterministic: the same image gives the same count.
#   --gdb    the cross-check: gdb starts QEMU behind a pipe (`target remote | qemu ... -gdb stdio
#            -S`), runs to measureBegin and single-steps (stepi) to measureEnd. Slower (a few ms
#            per instruction); it gave the same count on every image of the three presets.
#   --from-marker  for an image with a long run before the markers (capture_cost.cpp): gdb runs
#            QEMU to measureBegin, turns one instruction per block and the execution log on there
#            (`monitor singlestep on`, `monitor log exec,nochain`) and the log off at measureEnd;
#            the count is the logged blocks (the same as with -singlestep from the start).
# usage: count_instructions.sh [--gdb|--from-marker] MACHINE "QEMU OPTIONS" IMAGE   prints the count
# Exit 77 (a loud ctest SKIP) when qemu-system-arm (or, with gdb, gdb-multiarch) is missing.
set -euo pipefail
gdb=0 from=0
if [ "${1:-}" = "--gdb" ]; then
  gdb=1
  shift
elif [ "${1:-}" = "--from-marker" ]; then
  gdb=1 from=1
  shift
fi
machine=$1 options=$2 image=$3
tools=(qemu-system-arm arm-none-eabi-nm)
if [ "$gdb" -eq 1 ]; then tools+=(gdb-multiarch); fi
for tool in "${tools[@]}"; do
  if ! command -v "$tool" > /dev/null; then
    echo "count_instructions.sh: SKIPPED: $tool is not installed (scripts/setup.sh --tests)" >&2
    exit 77
  fi
done
limit=100000  # a step that runs away (a loop gone unbounded) ends the count here and fails
# shellcheck disable=SC2206,SC2054  # $options splits on purpose; the commas are one QEMU option
qemu=(qemu-system-arm -M "$machine" $options -nodefaults -nic none -display none -monitor none
      -semihosting-config enable=on,target=native -kernel "$image")
if [ "$from" -eq 1 ]; then
  log=$(mktemp)
  trap 'rm -f "$log"' EXIT
  timeout 600 gdb-multiarch -q -batch -nx "$image" \
    -ex "target remote | exec ${qemu[*]} -D $log -gdb stdio -S" -ex "break measureBegin" -ex "break measureEnd" \
    -ex "continue" -ex "monitor singlestep on" -ex "monitor log exec,nochain" -ex "continue" -ex "monitor log none" \
    -ex "python print('at: ' + gdb.selected_frame().name())" > "$log.gdb" 2>&1 || true
  if grep -q '^at: measureEnd$' "$log.gdb"; then
    n=$(grep -c '^Trace ' "$log")
  else
    n='' out=$(cat "$log.gdb")
  fi
  rm -f "$log.gdb"
elif [ "$gdb" -eq 1 ]; then
  out=$(timeout 600 gdb-multiarch -q -batch -nx "$image" -ex "target remote | exec ${qemu[*]} -gdb stdio -S" \
    -ex "break measureBegin" -ex "continue" -ex "python
end = int(gdb.parse_and_eval('(unsigned)&measureEnd')) & ~1
n = 0
while (int(gdb.parse_and_eval('\$pc')) & ~1) != end and n < $limit:
    gdb.execute('stepi', to_string=True)
    n += 1
print('instructions: %d' % n)
" 2>&1) || true  # the count line is the verdict (gdb's status on closing the pipe varies)
  n=$(echo "$out" | sed -n 's/^instructions: \([0-9]*\)$/\1/p')
else
  marker() {  # the marker's address as QEMU logs a pc: 8 hex digits, without the Thumb bit
    local a
    a=$(arm-none-eabi-nm "$image" | awk -v s="$1" '$3 == s {print $1; exit}')
    [ -n "$a" ] || { echo "count_instructions.sh: no symbol $1 in $image" >&2; exit 1; }
    printf '%08x' $((16#$a & ~1))
  }
  begin=$(marker measureBegin) end=$(marker measureEnd)
  # the log is QEMU's stderr; awk stops reading at the second marker (QEMU then ends on the pipe)
  out=$( (timeout 300 "${qemu[@]}" -singlestep -d exec,nochain 2>&1 > /dev/null || true) |
    awk -v b="$begin" -v e="$end" -v limit="$limit" '
      /^Trace / { split($0, f, "/"); pc = f[2]
                  if (!on && pc == b) on = 1
                  if (on && (pc == e || n >= limit)) { print "instructions: " n; exit }
                  if (on) n++ }')
  n=${out#instructions: }
fi
if [ -z "$n" ]; then
  echo "$out" >&2
  echo "count_instructions.sh: no count from $image (did it reach both markers?)" >&2
  exit 1
fi
if [ "$from" -eq 0 ] && [ "$n" -ge "$limit" ]; then
  echo "count_instructions.sh: measureEnd not reached within $limit instructions" >&2
  exit 1
fi
echo "$n"
