#!/usr/bin/env bash
# Counts the instructions an emulated Cortex-M executes from measureBegin() to measureEnd() in a
# bare-metal image (tests/bench/target/step_cost.cpp): gdb starts qemu-system-arm behind a pipe
# (`target remote | qemu ... -gdb stdio -S`: no port, no wait for it to listen), runs to the
# first marker and single-steps (stepi) to the second. QEMU 7.2 here has no TCG plugins, so
# single-stepping is the exact count; it is deterministic (the same image gives the same count).
# usage: count_instructions.sh MACHINE "QEMU OPTIONS" IMAGE     prints "N" (the count) on stdout
# Needs gdb-multiarch and qemu-system-arm; exit 77 (a loud ctest SKIP) when one is missing.
set -euo pipefail
machine=$1 options=$2 image=$3
for tool in gdb-multiarch qemu-system-arm; do
  if ! command -v "$tool" > /dev/null; then
    echo "count_instructions.sh: SKIPPED: $tool is not installed (scripts/setup.sh --tests)" >&2
    exit 77
  fi
done
limit=100000  # a step that runs away (a loop gone unbounded) ends the count here and fails the gate
out=$(timeout 300 gdb-multiarch -q -batch -nx "$image" \
  -ex "target remote | exec qemu-system-arm -M $machine $options -nodefaults -nic none -display none -monitor none -semihosting-config enable=on,target=native -kernel $image -gdb stdio -S" \
  -ex "break measureBegin" -ex "continue" -ex "python
end = int(gdb.parse_and_eval('(unsigned)&measureEnd')) & ~1
n = 0
while (int(gdb.parse_and_eval('\$pc')) & ~1) != end and n < $limit:
    gdb.execute('stepi', to_string=True)
    n += 1
print('instructions: %d' % n)
" 2>&1) || true  # the count line is the verdict (gdb's status on closing the pipe varies)
n=$(echo "$out" | sed -n 's/^instructions: \([0-9]*\)$/\1/p')
if [ -z "$n" ]; then
  echo "$out" >&2
  echo "count_instructions.sh: no count from $image (did it reach measureBegin?)" >&2
  exit 1
fi
if [ "$n" -ge "$limit" ]; then
  echo "count_instructions.sh: measureEnd not reached within $limit instructions" >&2
  exit 1
fi
echo "$n"
