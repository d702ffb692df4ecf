#!/usr/bin/env bash
# The flight core's CppUTest suite on every target, under QEMU (CI part of issue 10; called from
# scripts/test.sh after scripts/setup.sh --tests installed the cross compilers and QEMU).
# For each cross preset (CMakePresets.json): CppUTest for the target from Debian's source
# (scripts/ci/cpputest.sh, once per target into build/cpputest/<preset>), configure, build,
# ctest -j (the suite runs through CMAKE_CROSSCOMPILING_EMULATOR: cmake/RwtachoEmulator.cmake).
# Prints the time of each target. usage: scripts/ci/cross.sh [PRESET...] (default: all six)
set -euo pipefail
cd "$(dirname "$0")/../.."
declare -A toolchain=(
  [cortex-m4f]=arm-none-eabi-cortex-m4f [cortex-m3]=arm-none-eabi-cortex-m3 [cortex-m0]=arm-none-eabi-cortex-m0
  [armhf]=arm-linux-gnueabihf [aarch64]=aarch64-linux-gnu [riscv64]=riscv64-linux-gnu)
presets=("$@")
if [ ${#presets[@]} -eq 0 ]; then
  presets=(cortex-m4f cortex-m3 cortex-m0 armhf aarch64 riscv64)
fi
jobs=$(nproc 2>/dev/null || echo 2)
summary=()
for preset in "${presets[@]}"; do
  tc=${toolchain[$preset]:-}
  if [ -z "$tc" ]; then
    echo "cross.sh: unknown preset '$preset' (known: ${!toolchain[*]})" >&2
    exit 2
  fi
  start=$(date +%s)
  RWTACHO_JOBS=$jobs scripts/ci/cpputest.sh "toolchains/$tc.cmake" "build/cpputest/$preset"
  cmake --preset "$preset" > "build/$preset.configure.log" 2>&1 || { cat "build/$preset.configure.log"; exit 1; }
  cmake --build --preset "$preset" -j "$jobs"
  # -j: every test is one QEMU (or qemu-user) process, single-threaded, in virtual time (-icount)
  # or counting instructions, so two at once give the same results in about half the wall time;
  # the tests that build an image in the tree hold a RESOURCE_LOCK (tests/firmware)
  ctest --preset "$preset" -j "$jobs"
  summary+=("$preset: $(($(date +%s) - start)) s")
done
# issue 10: the soft-float Cortex-M3 must not be slower than the hard-float M4F (the core has no
# float); and the comparison bites (a step with a loop over the window as the "soft" image)
if [[ " ${presets[*]} " == *" cortex-m4f "* && " ${presets[*]} " == *" cortex-m3 "* ]]; then
  img=tests/bench/target/step_cost
  tests/bench/target/check_soft_not_slower.sh mps2-an386 "build/cortex-m4f/${img}_w18" mps2-an385 "build/cortex-m3/${img}_w18"
  if tests/bench/target/check_soft_not_slower.sh mps2-an386 "build/cortex-m4f/${img}_w18" mps2-an385 \
      "build/cortex-m3/${img}_grows_w128" > /dev/null 2>&1; then
    echo "cross.sh: check_soft_not_slower.sh passed a slower soft-float step" >&2
    exit 1
  fi
fi
echo "cross.sh: the core's suite passed on: ${summary[*]}"
