#!/usr/bin/env bash
# Counts the instructions one SpeedTask::step executes on an emulated Cortex-M (the method of
# docs/targets.md): builds tests/bench/target/step_cost.cpp for the target with the MinSizeRel
# flight libraries of scripts/footprint.sh's build, runs it under qemu-system-arm with its gdb
# stub, and single-steps (stepi) from measureBegin() to measureEnd(), counting. QEMU here has
# no TCG plugins, so single-stepping is the exact count. Needs gdb-multiarch.
# usage: count_step.sh PRESET WINDOW   (e.g. cortex-m4f 18); prints "step: N instructions"
set -euo pipefail
cd "$(dirname "$0")/../../.."
preset=$1 window=$2
declare -A toolchain=([cortex-m4f]=arm-none-eabi-cortex-m4f [cortex-m3]=arm-none-eabi-cortex-m3
                      [cortex-m0]=arm-none-eabi-cortex-m0)
declare -A machine=([cortex-m4f]=mps2-an386 [cortex-m3]=mps2-an385 [cortex-m0]=microbit)
# the footprint build links for 4 MiB of flash and RAM (the MPS2 memory); the micro:bit's nRF51
# is enlarged to match, as for the test suite (docs/targets.md)
declare -A options=([cortex-m4f]="" [cortex-m3]="" [cortex-m0]="-global nrf51-soc.sram-size=0x400000 -global nrf51-soc.flash-size=0x400000")
tc=toolchains/${toolchain[$preset]:?unknown preset}.cmake
b=build/footprint-$preset
[ -f "$b/src/core/librwtacho_core.a" ] || scripts/footprint.sh "$preset" > /dev/null
cpu=$(sed -n 's/^set(RWTACHO_CPU_FLAGS "\(.*\)")$/\1/p' "$tc")
elf=$b/step_cost_w$window.elf
# shellcheck disable=SC2086
arm-none-eabi-g++ $cpu -std=c++17 -Os -g -fno-exceptions -fno-rtti -fno-threadsafe-statics -Iinclude -Ihal/include \
  -DRWTACHO_MODEL_INTEGER_ONLY=1 -DSTEP_COST_WINDOW="$window" -nostartfiles -T "$b/platform/runtime/cortex_m/cortex_m.ld" \
  --specs=nano.specs --specs=nosys.specs tests/bench/target/step_cost.cpp platform/runtime/cortex_m/semihosting.c \
  "$(find "$b/platform/runtime" -name 'startup.c.o*')" "$b/src/core/librwtacho_core.a" "$b/src/model/librwtacho_model.a" \
  -Iplatform/runtime/cortex_m/include -o "$elf"
port=$((20000 + RANDOM % 20000))
# shellcheck disable=SC2086
qemu-system-arm -M "${machine[$preset]}" ${options[$preset]} -nodefaults -nic none -display none -monitor none \
  -semihosting-config enable=on,target=native -kernel "$elf" -gdb "tcp::$port" -S &
qemu=$!
trap 'kill $qemu 2>/dev/null || true' EXIT
sleep 1
gdb-multiarch -q -batch -nx "$elf" -ex "target remote :$port" -ex "break measureBegin" -ex "continue" \
  -ex "python
end = int(gdb.parse_and_eval('(unsigned)&measureEnd')) & ~1
n = 0
while (int(gdb.parse_and_eval('\$pc')) & ~1) != end and n < 100000:
    gdb.execute('stepi', to_string=True)
    n += 1
print('step: %d instructions (measureBegin..measureEnd, window %s, ${preset})' % (n, '$window'))
" 2>&1 | grep '^step:'
