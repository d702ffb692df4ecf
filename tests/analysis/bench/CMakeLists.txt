# Analysis benchmark (Google Benchmark, Debian's libbenchmark-dev). Figures and the exact command
# are in docs/analysis.md ("Speed"). Not a test: run build/<dir>/tests/analysis/bench/analysis_bench.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: tests/analysis/bench skipped")
  return()
endif()
add_executable(analysis_bench bench_analysis.cpp)
target_link_libraries(analysis_bench PRIVATE rwtacho_analysis rwtacho_sim rwtacho_effects benchmark::benchmark)
rwtacho_host_target(analysis_bench)
# Smoke run so the benchmark cannot rot: the 100 000-sample case once.
add_test(NAME analysis_bench_smoke COMMAND analysis_bench --benchmark_filter=BM_CompareAndDiagnose/100000/1)
set_tests_properties(analysis_bench_smoke PROPERTIES TIMEOUT 300 LABELS "analysis;bench")
# Across the operating range, on logs from the independent generator (tests/analysis/speed_logs.py).
add_executable(analysis_grid_bench bench_speed_grid.cpp)
target_link_libraries(analysis_grid_bench PRIVATE rwtacho_analysis rwtacho_io benchmark::benchmark)
rwtacho_host_target(analysis_grid_bench)
# The edge jitter's row DP alone (docs/analysis.md, "Eleventh round: the million-sample log").
add_executable(poisson_binomial_bench bench_poisson_binomial.cpp)
target_include_directories(poisson_binomial_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/analysis)
target_link_libraries(poisson_binomial_bench PRIVATE rwtacho_analysis benchmark::benchmark)
rwtacho_host_target(poisson_binomial_bench)
