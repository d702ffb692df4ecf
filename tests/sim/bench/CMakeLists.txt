# Simulator benchmarks (Google Benchmark, Debian's libbenchmark-dev). Figures and the exact
# commands are in docs/simulator.md. Not a test: run build/<dir>/tests/sim/bench/sim_bench.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: tests/sim/bench skipped")
  return()
endif()
add_executable(sim_bench bench_simulator.cpp)
target_link_libraries(sim_bench PRIVATE rwtacho_sim rwtacho_effects rwtacho_model benchmark::benchmark)
rwtacho_host_target(sim_bench)
# Smoke run so the benchmarks cannot rot: one short repetition of the cheapest cases.
add_test(NAME sim_bench_smoke
         COMMAND sim_bench --benchmark_filter=BM_CountLogFastPath/18/60$|BM_EdgeStreamConstantSpeed/18/6000$
                 --benchmark_min_time=0.01)
set_tests_properties(sim_bench_smoke PROPERTIES TIMEOUT 60 LABELS "sim;bench")
