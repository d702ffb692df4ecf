# Benchmarks. Figures and the commands that produce them: docs/flight-core.md.
#
# Sections (append new ones at the end, each with its own banner):
#   1. Flight core: Google Benchmark (ns/op, reported only)
#   2. Flight core: callgrind instruction counts (deterministic; one ctest asserts O(1))

# =============================================================================================
# 1. Flight core: Google Benchmark (ns/op, reported only)
# =============================================================================================
if(RWTACHO_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG QUIET)
  if(benchmark_FOUND)
    add_executable(bench_core bench_core.cpp)
    target_link_libraries(bench_core PRIVATE rwtacho_core benchmark::benchmark)
    rwtacho_host_target(bench_core)
  else()
    message(STATUS "rwtacho bench: Google Benchmark not found (libbenchmark-dev); bench_core not built")
  endif()
endif()

# =============================================================================================
# 2. Flight core: callgrind instruction counts
#    bench_core_instructions            reports instructions per ISR call and per step (W 1, 18, 128)
#    bench_instructions_flat_in_window  asserts the step and the window push are O(1) in W
# =============================================================================================
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h RWTACHO_HAVE_CALLGRIND_H)
find_program(RWTACHO_VALGRIND valgrind)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(RWTACHO_HAVE_CALLGRIND_H AND RWTACHO_VALGRIND AND NOT RWTACHO_SANITIZE)
  add_executable(callgrind_driver callgrind_driver.cpp)
  target_link_libraries(callgrind_driver PRIVATE rwtacho_core)
  rwtacho_host_target(callgrind_driver)
  set(callgrind_cmd Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/run_callgrind.py
                    --valgrind ${RWTACHO_VALGRIND} --driver $<TARGET_FILE:callgrind_driver>
                    --work ${CMAKE_CURRENT_BINARY_DIR}/callgrind --windows 1 18 128 --pulses 18 256)
  add_test(NAME bench_instructions_flat_in_window COMMAND ${callgrind_cmd} --assert-flat)
  set_tests_properties(bench_instructions_flat_in_window PROPERTIES LABELS "bench;checks" TIMEOUT 300
                                                                   SKIP_RETURN_CODE 77)
else()
  message(STATUS "rwtacho bench: valgrind or valgrind/callgrind.h missing (or sanitizers on); "
                 "instruction-count test not added")
endif()
