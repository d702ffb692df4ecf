#!/usr/bin/env bash
# Counts the instructions one SpeedTask::step executes on an emulated Cortex-M (the method of
# docs/targets.md), by hand for one window: builds the MinSizeRel flight libraries of PRESET's
# target in build/step-cost-PRESET (incrementally: never a stale library), links
# tests/bench/target/step_cost.cpp against them and counts with count_instructions.sh. The CI
# gate is the ctest bench_step_instructions of each bare-metal preset (CMakeLists.txt here).
# With --capture KIND P MILLIRPM it counts one step with a capture estimator instead
# (capture_cost.cpp: KIND 1 calibrated, 2 T, 3 M/T; P pulses; the wheel's speed in millirpm).
# usage: count_step.sh PRESET WINDOW [--gdb] [--capture KIND P MILLIRPM]
#        (e.g. cortex-m4f 18); prints "step: N instructions"
set -euo pipefail
cd "$(dirname "$0")/../../.."
preset=$1 window=$2
shift 2
method='' tag='' source=tests/bench/target/step_cost.cpp defines=(-DSTEP_COST_WINDOW="$window") what="window $window"
while [ $# -gt 0 ]; do
  case "$1" in
    --gdb) method=--gdb; shift ;;
    --capture)
      [ -n "$method" ] || method=--from-marker  # a long run before the markers
      source=tests/bench/target/capture_cost.cpp tag=_$2_$3_$4 what="window $window, estimator $2, P $3, $4 millirpm"
      # the pattern learned: 3 of the largest windows and 12 revolutions (Ts 0.1 s) before the step
      samples=$((3 * 128 + 7200000 / $4 + 20))  # the same sample whatever the window
      defines=(-DCAPTURE_WINDOW="$window" -DCAPTURE_KIND="$2" -DCAPTURE_PULSES="$3" -DCAPTURE_MILLIRPM="$4"
               -DCAPTURE_SAMPLES="$samples")
      shift 4 ;;
    *) echo "count_step.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
declare -A toolchain=([cortex-m4f]=arm-none-eabi-cortex-m4f [cortex-m3]=arm-none-eabi-cortex-m3
                      [cortex-m0]=arm-none-eabi-cortex-m0)
declare -A machine=([cortex-m4f]=mps2-an386 [cortex-m3]=mps2-an385 [cortex-m0]=microbit)
# the build links for 4 MiB of flash and RAM (the MPS2 memory); the micro:bit's nRF51 is
# enlarged to match, as for the test suite (docs/targets.md)
declare -A options=([cortex-m4f]="" [cortex-m3]="" [cortex-m0]="-global nrf51-soc.sram-size=0x400000 -global nrf51-soc.flash-size=0x400000")
tc=toolchains/${toolchain[$preset]:?unknown preset $preset}.cmake
b=build/step-cost-$preset
if [ ! -f "$b/build.ninja" ]; then
  cmake -S . -B "$b" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$tc" -DCMAKE_BUILD_TYPE=MinSizeRel -DRWTACHO_PLATFORM=stub \
    -DRWTACHO_BUILD_HOST_TOOLS=OFF -DRWTACHO_BUILD_TESTS=OFF -DRWTACHO_BUILD_BENCHMARKS=OFF > "$b.log" 2>&1 ||
    { cat "$b.log"; exit 1; }
fi
cmake --build "$b" >> "$b.log" 2>&1 || { tail -30 "$b.log"; exit 1; }
cpu=$(sed -n 's/^set(RWTACHO_CPU_FLAGS "\(.*\)")$/\1/p' "$tc")
elf=$b/$(basename "$source" .cpp)_w$window$tag.elf
# shellcheck disable=SC2086
arm-none-eabi-g++ $cpu -std=c++17 -Os -g -fno-exceptions -fno-rtti -fno-threadsafe-statics -Iinclude -Ihal/include \
  -DRWTACHO_MODEL_INTEGER_ONLY=1 "${defines[@]}" -nostartfiles -T "$b/platform/runtime/cortex_m/cortex_m.ld" \
  --specs=nano.specs --specs=nosys.specs "$source" platform/runtime/cortex_m/semihosting.c \
  "$(find "$b/platform/runtime" -name 'startup.c.o*')" "$b/src/core/librwtacho_core.a" "$b/src/model/librwtacho_model.a" \
  -Iplatform/runtime/cortex_m/include -o "$elf"
n=$(tests/bench/target/count_instructions.sh $method "${machine[$preset]}" "${options[$preset]}" "$elf")
echo "step: $n instructions (measureBegin..measureEnd, $what, $preset${method:+, $method})"
