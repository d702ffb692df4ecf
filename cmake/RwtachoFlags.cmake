# Compiler flags, in two profiles.
#
# Flight code (hal, core, the integer part of the model): every warning that matters is an error,
# no exceptions, no RTTI, and on x86-64 hosts -mgeneral-regs-only, so that any floating-point
# operation that reaches generated code is a compile error (this is how CI proves "no float").
# Host code (simulator, analysis, CLI, tests): strict warnings as errors, exceptions allowed only
# where the C++ library forces them (the code itself reports errors as values).

set(RWTACHO_FLIGHT_WARNINGS
    -Wall -Wextra -Wpedantic -Werror
    -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion -Wfloat-equal
    -Wcast-align -Wcast-qual -Wold-style-cast -Wnull-dereference -Wundef
    -Wmissing-declarations -Wnon-virtual-dtor -Woverloaded-virtual -Wimplicit-fallthrough
    -Wswitch-enum -Wvla -Walloca -Wformat=2)

set(RWTACHO_HOST_WARNINGS
    -Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
    -Wimplicit-fallthrough -Wvla -Wformat=2)

# -mgeneral-regs-only exists for x86-64, AArch64 and (GCC) 32-bit Arm: with it a Cortex-M4F build
# of the core cannot use its FPU either; FPU-less cores are also covered by the soft-float symbol
# scan (tests/checks: checks_symbols_core, checks_cross_core_*).
option(RWTACHO_FLIGHT_NO_FPU_CHECK "Compile flight code with -mgeneral-regs-only (x86-64/AArch64/Arm)" ON)
set(RWTACHO_FLIGHT_ARCH_FLAGS "")
if(RWTACHO_FLIGHT_NO_FPU_CHECK AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|aarch64|arm64|arm)$")
  list(APPEND RWTACHO_FLIGHT_ARCH_FLAGS -mgeneral-regs-only)
endif()

# GCC writes a call graph per object (-fcallgraph-info=su); tests/checks/check_callgraph.py proves
# from it that the flight code has no recursion and reports its worst-case stack.
set(RWTACHO_FLIGHT_ANALYSIS_FLAGS "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 10)
  list(APPEND RWTACHO_FLIGHT_ANALYSIS_FLAGS -fcallgraph-info=su -fstack-usage)
endif()

# The flight options as one list: rwtacho_flight_target applies it, and tests/checks compiles its
# deliberately bad sources (tests/checks/violations) with exactly the same list.
set(RWTACHO_FLIGHT_LANGUAGE_FLAGS -fno-exceptions -fno-rtti -fno-threadsafe-statics)
set(RWTACHO_FLIGHT_COMPILE_OPTIONS ${RWTACHO_FLIGHT_WARNINGS} ${RWTACHO_FLIGHT_ARCH_FLAGS}
                                   ${RWTACHO_FLIGHT_ANALYSIS_FLAGS} ${RWTACHO_FLIGHT_LANGUAGE_FLAGS})

function(rwtacho_flight_target tgt)
  target_compile_options(${tgt} PRIVATE ${RWTACHO_FLIGHT_COMPILE_OPTIONS})
  # the model's double forms stay out of flight translation units (equations.hpp)
  target_compile_definitions(${tgt} PRIVATE RWTACHO_MODEL_INTEGER_ONLY=1)
endfunction()

function(rwtacho_host_target tgt)
  target_compile_options(${tgt} PRIVATE ${RWTACHO_HOST_WARNINGS})
endfunction()

# Sanitizers (host-asan, host-tsan and host-fuzz presets): cmake/RwtachoSanitizers.cmake.
include(RwtachoSanitizers)
