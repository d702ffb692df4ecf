#!/usr/bin/env bash
# Flight rule (f): the flight libraries cross-compile for a target with the project's
# warnings-as-errors flags, and their object code passes the symbol check with the target's nm
# (no heap, exceptions, RTTI, float helpers, atexit/__dso_handle, OS): the core, the HAL's
# contracts (one static backend each: tests/checks/hal_contracts.cpp) and the flight platform
# library. The ISR object (pulse_counter) must define the interrupt paths of both sync policies
# (or of the critical-section one where there are no lock-free atomics) and need no symbol from
# outside at all: its guard is unlinkable, so an ISR path that took it would show.
# usage: cross_build.sh SOURCE_DIR TOOLCHAIN_FILE WORK_DIR CHECKS_DIR PYTHON [PLATFORM]
set -euo pipefail
src=$1 toolchain=$2 work=$3 checks=$4 python=$5 platform=${6:-stub}
cxx=$(sed -n 's/^set(CMAKE_CXX_COMPILER \(.*\))$/\1/p' "$toolchain")
nm=${cxx%g++}nm
if ! command -v "$cxx" > /dev/null 2>&1; then
  echo "SKIP: $cxx not installed (scripts/setup.sh --tests installs the cross compilers)"
  exit 77
fi
rm -rf "$work"
cmake -S "$src" -B "$work" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$toolchain" -DCMAKE_BUILD_TYPE=MinSizeRel \
  -DRWTACHO_PLATFORM="$platform" -DRWTACHO_BUILD_HOST_TOOLS=OFF -DRWTACHO_BUILD_TESTS=OFF \
  -DRWTACHO_BUILD_BENCHMARKS=OFF > "$work.configure.log" 2>&1 || { cat "$work.configure.log"; exit 1; }
cmake --build "$work"
cpuflags=$(sed -n 's/^set(RWTACHO_CPU_FLAGS "\(.*\)")$/\1/p' "$toolchain")
compile() {  # compile SOURCE OBJECT [extra flags]: the flight language flags for this target
  local source=$1 object=$2
  shift 2
  # shellcheck disable=SC2086
  "$cxx" $cpuflags "$@" -std=c++17 -Os -fno-exceptions -fno-rtti -fno-threadsafe-statics \
    -I"$src/include" -I"$src/hal/include" -c "$source" -o "$object"
}
objects() { find "$work/$1" -name "$2" | sort; }
"$python" "$checks/check_symbols.py" --nm "$nm" "$work/src/core/librwtacho_core.a"
mapfile -t hal < <(objects hal 'hal_contracts.cpp.o*')
"$python" "$checks/check_symbols.py" --nm "$nm" "${hal[@]}"
"$python" "$checks/check_symbols.py" --nm "$nm" "$work/platform/$platform/librwtacho_platform.a"

# isr_self_contained OBJECT: defines the ISR paths, needs nothing from outside
isr_self_contained() {
  local undefined defined
  undefined=$("$nm" -u "$1" | awk '{print $NF}')
  if [ -n "$undefined" ]; then
    echo "ISR object $(basename "$1") needs symbols from outside: $undefined"
    return 1
  fi
  defined=$("$nm" -C --defined-only "$1" | grep -c 'ISR_' || true)
  if [ "$defined" -lt 4 ]; then
    echo "ISR object $(basename "$1") defines $defined ISR_ functions (< 4): the check would check nothing"
    return 1
  fi
  echo "ISR object $(basename "$1"): $defined ISR_ functions, no external symbol"
}
isr=$(objects src/core 'pulse_counter.cpp.o*' | head -1)
isr_self_contained "$isr" || { echo "FAIL"; exit 1; }
# the cycle goal on the bare-metal targets (docs/targets.md): each ISR entry straight-line and
# within 20 instructions, excluding exception entry and exit; a long and a branching one are caught
if grep -q 'CMAKE_SYSTEM_NAME Generic' "$toolchain"; then
  objdump=${cxx%g++}objdump
  "$python" "$checks/check_isr_length.py" --objdump "$objdump" --max 20 "$isr"
  compile "$checks/violations/isr_too_long.cpp" "$work/violation_isr_too_long.o"
  if "$python" "$checks/check_isr_length.py" --objdump "$objdump" --max 20 "$work/violation_isr_too_long.o" \
      > "$work/violation_isr_too_long.log" 2>&1 || ! grep -q 'OVER 20' "$work/violation_isr_too_long.log" ||
      ! grep -q 'NOT STRAIGHT-LINE' "$work/violation_isr_too_long.log"; then
    cat "$work/violation_isr_too_long.log"
    echo "FAIL: violations/isr_too_long.cpp was not reported as too long and branching"
    exit 1
  fi
  echo "caught: violations/isr_too_long.cpp by check_isr_length: $(tail -1 "$work/violation_isr_too_long.log")"
fi

# stack: worst case of each ISR entry and of one sampling step on this target (-fcallgraph-info
# of the MinSizeRel flight build), under the budgets of docs/targets.md. The 32-bit targets call
# libgcc's 64-bit integer helpers (task side only), which are outside the graph: allowed by name.
libgcc=(__aeabi_uldivmod __aeabi_ldivmod __aeabi_lmul __aeabi_llsl __aeabi_llsr __aeabi_lasr __aeabi_uidiv __aeabi_uidivmod __aeabi_idiv __aeabi_idivmod
        __udivdi3 __divdi3 __umoddi3 __moddi3 __udivmoddi4 __divmoddi4 __muldi3)
# The step with a capture estimator (SpeedTask::sampleWithCapture: the step, then the calibrated /
# T / M/T estimators with their 128-bit interval arithmetic) has its own budget, 1280 B.
budgets=(--entry "ISR_onEdge=64" --entry "ISR_onTick=64" --entry "ISR_total=64"
         --entry "SpeedTask<.*>::step=512" --entry "SpeedTask<.*>::configure=512"
         --entry "SpeedTask<.*>::sampleWithCapture=1280")
mapfile -t graphs < <(objects src/core '*.ci')
"$python" "$checks/check_callgraph.py" "${budgets[@]}" "${libgcc[@]/#/--allow-external=}" "${graphs[@]}"

# heap: the core, the HAL contracts and the platform link into an image with every allocator
# wrapped and no wrapper defined (bare metal: the image the Cortex-M runtime starts)
wrap=-Wl,--wrap=malloc,--wrap=free,--wrap=calloc,--wrap=realloc,--wrap=_sbrk,--wrap=_malloc_r,--wrap=_free_r
wrap+=,--wrap=_Znwj,--wrap=_Znaj,--wrap=_ZdlPv,--wrap=_ZdaPv,--wrap=_ZdlPvj,--wrap=_Znwm,--wrap=_ZdlPvm
link_image() {  # link_image OUTPUT EXTRA_OBJECT...: the flight libraries with the allocators wrapped
  local out=$1
  shift
  if grep -q 'CMAKE_SYSTEM_NAME Generic' "$toolchain"; then
    # shellcheck disable=SC2086
    "$cxx" $cpuflags -Os -nostartfiles -T "$work/platform/runtime/cortex_m/cortex_m.ld" --specs=nano.specs \
      --specs=nosys.specs "$wrap" "$@" "$work/platform/$platform/librwtacho_platform.a" \
      "$work/src/core/librwtacho_core.a" "$work/src/model/librwtacho_model.a" \
      "$(objects platform/runtime 'startup.c.o*')" -o "$out"
  else
    # shellcheck disable=SC2086
    "$cxx" $cpuflags -Os "$wrap" "$@" "$work/platform/$platform/librwtacho_platform.a" \
      "$work/src/core/librwtacho_core.a" "$work/src/model/librwtacho_model.a" -o "$out"
  fi
}
compile "$checks/flight_link.cpp" "$work/flight_link.o" -I"$src/platform/include"
link_image "$work/flight_link.elf" "$work/flight_link.o" > "$work/flight_link.log" 2>&1 ||
  { cat "$work/flight_link.log"; echo "FAIL: the flight libraries do not link with the allocators wrapped"; exit 1; }
echo "heap: the flight libraries link with malloc/free/new/delete/_sbrk wrapped and no wrapper defined"

# and a broken rule is caught on this target: by the compiler under the flight flags
# (-mgeneral-regs-only makes float a compile error even with an FPU) or by the symbol scan
for bad in uses_float calls_new throws; do
  if ! compile "$checks/violations/$bad.cpp" "$work/violation_$bad.o" -mgeneral-regs-only > "$work/violation_$bad.log" 2>&1; then
    echo "caught: violations/$bad.cpp by the compiler: $(grep -m1 error "$work/violation_$bad.log")"
    continue
  fi
  if "$python" "$checks/check_symbols.py" --nm "$nm" "$work/violation_$bad.o" > "$work/violation_$bad.log" 2>&1; then
    echo "FAIL: violations/$bad.cpp built for this target passed both the compiler and check_symbols"
    exit 1
  fi
  echo "caught: violations/$bad.cpp by check_symbols: $(head -1 "$work/violation_$bad.log")"
done
# a frame over the budget
compile "$checks/violations/big_stack.cpp" "$work/violation_big_stack.o" -fcallgraph-info=su
if "$python" "$checks/check_callgraph.py" --entry "ISR_bigFrame=64" "$work/violation_big_stack.ci" \
    > "$work/violation_big_stack.log" 2>&1; then
  echo "FAIL: violations/big_stack.cpp passed check_callgraph on this target"
  exit 1
fi
echo "caught: violations/big_stack.cpp by check_callgraph: $(grep -m1 VIOLATED "$work/violation_big_stack.log")"
# an allocation in an image linked with the allocators wrapped
if link_image "$work/violation_heap.elf" "$work/flight_link.o" "$work/violation_calls_new.o" \
    > "$work/violation_heap.log" 2>&1; then
  echo "FAIL: an image with violations/calls_new.cpp linked with the allocators wrapped"
  exit 1
fi
echo "caught: violations/calls_new.cpp by the wrapped link: $(grep -m1 -o "undefined reference to .*" "$work/violation_heap.log")"
# an interrupt path that takes the task's critical section (issue 8 item 5)
compile "$checks/violations/isr_takes_guard.cpp" "$work/violation_isr_takes_guard.o"
if isr_self_contained "$work/violation_isr_takes_guard.o" > "$work/violation_isr_takes_guard.log"; then
  echo "FAIL: violations/isr_takes_guard.cpp passed the ISR object check"
  exit 1
fi
echo "caught: violations/isr_takes_guard.cpp: $(head -1 "$work/violation_isr_takes_guard.log")"
# a HAL interface with a public virtual destructor (issue 8 item 6) needs operator delete
compile "$checks/violations/virtual_dtor_backend.cpp" "$work/violation_virtual_dtor.o"
if "$python" "$checks/check_symbols.py" --nm "$nm" "$work/violation_virtual_dtor.o" > "$work/violation_virtual_dtor.log" 2>&1; then
  echo "FAIL: violations/virtual_dtor_backend.cpp passed check_symbols"
  exit 1
fi
echo "caught: violations/virtual_dtor_backend.cpp by check_symbols: $(head -1 "$work/violation_virtual_dtor.log")"
echo "OK: $(basename "$toolchain" .cmake): core, HAL contracts and platform '$platform' built with -Werror, symbols clean, ISR object self-contained"
