#!/usr/bin/env bash
# Flight rule (f): the target-portable part (hal, model, core) cross-compiles for a bare-metal
# target with the project's warnings-as-errors flags, and its object code passes the symbol
# check with the target's nm (no heap, exceptions, RTTI, float helpers, OS); the ISR object
# (pulse_counter) needs no runtime helper at all.
# usage: cross_build.sh SOURCE_DIR TOOLCHAIN_FILE WORK_DIR CHECKS_DIR PYTHON
set -euo pipefail
src=$1 toolchain=$2 work=$3 checks=$4 python=$5
cxx=$(sed -n 's/^set(CMAKE_CXX_COMPILER \(.*\))$/\1/p' "$toolchain")
nm=${cxx%g++}nm
if ! command -v "$cxx" > /dev/null 2>&1; then
  echo "SKIP: $cxx not installed (scripts/setup.sh --tests installs gcc-arm-none-eabi)"
  exit 77
fi
rm -rf "$work"
cmake -S "$src" -B "$work" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$toolchain" > "$work.configure.log" 2>&1 ||
  { cat "$work.configure.log"; exit 1; }
cmake --build "$work"
"$python" "$checks/check_symbols.py" --nm "$nm" "$work/src/core/librwtacho_core.a"
isr=$(find "$work/src/core" -name 'pulse_counter.cpp.obj' -o -name 'pulse_counter.cpp.o' | head -1)
undefined=$("$nm" -u "$isr" | awk '{print $NF}')
if [ -n "$undefined" ]; then
  echo "FAIL: the ISR object $isr needs runtime helpers: $undefined"
  exit 1
fi
# and a broken rule is caught on this target: by the compiler under the flight flags
# (-mgeneral-regs-only makes float a compile error even with an FPU) or by the symbol scan
cpuflags=$(sed -n 's/^set(RWTACHO_CPU_FLAGS "\(.*\)")$/\1/p' "$toolchain")
for bad in uses_float calls_new throws; do
  # shellcheck disable=SC2086
  if ! "$cxx" $cpuflags -mgeneral-regs-only -std=c++17 -O2 -fno-exceptions -fno-rtti -I"$src/include" \
      -c "$checks/violations/$bad.cpp" -o "$work/violation_$bad.o" > "$work/violation_$bad.log" 2>&1; then
    echo "caught: violations/$bad.cpp by the compiler: $(grep -m1 error "$work/violation_$bad.log")"
    continue
  fi
  if "$python" "$checks/check_symbols.py" --nm "$nm" "$work/violation_$bad.o" > "$work/violation_$bad.log" 2>&1; then
    echo "FAIL: violations/$bad.cpp built for this target passed both the compiler and check_symbols"
    exit 1
  fi
  echo "caught: violations/$bad.cpp by check_symbols: $(head -1 "$work/violation_$bad.log")"
done
echo "OK: $(basename "$toolchain" .cmake): core built with -Werror, symbols clean, ISR object self-contained"
