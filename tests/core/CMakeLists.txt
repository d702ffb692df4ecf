# Flight-core suite (CppUTest): the suite that also runs on emulated targets. CppUTest comes from
# Debian's package; its CMake config is broken (points at /usr/lib/include), pkg-config works.
# One test file per module; every property test is seeded (tests/core/test_support.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)

# Shared fakes of the hal/ contracts (tests/fakes/README.md), for every suite.
add_library(rwtacho_test_fakes INTERFACE)
target_include_directories(rwtacho_test_fakes INTERFACE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(rwtacho_test_fakes INTERFACE rwtacho_hal)

add_executable(core_tests
  main.cpp
  test_fixed_point.cpp
  test_fixed_equations.cpp
  test_pulse_counter.cpp
  test_tick_latch.cpp
  test_sync.cpp
  test_moving_window.cpp
  test_estimator.cpp
  test_band_monitor.cpp
  test_speed_task.cpp
  test_fault_cases.cpp
  test_tick_timing.cpp
  test_reconfigure.cpp
  test_config_range.cpp
  test_fault_property.cpp
  test_healthy_sweep.cpp
  test_calibrated_estimator.cpp
  test_edge_ring.cpp
  test_interval_speed.cpp
  test_pulse_health.cpp
  test_t_mt_method.cpp
  test_wide_math.cpp
)
target_link_libraries(core_tests PRIVATE rwtacho_core rwtacho_model rwtacho_test_fakes PkgConfig::CPPUTEST)
target_compile_options(core_tests PRIVATE ${RWTACHO_HOST_WARNINGS})
add_test(NAME core_tests COMMAND core_tests -v)
set_tests_properties(core_tests PROPERTIES TIMEOUT 60 LABELS "core")

# The same fault and healthy-wheel properties with RWTACHO_SWEEP_SCALE times the wheels, host only
# (the target suite above keeps its runtime modest).
add_executable(core_sweep main.cpp test_fault_property.cpp test_healthy_sweep.cpp)
target_compile_definitions(core_sweep PRIVATE RWTACHO_SWEEP_SCALE=40)
target_link_libraries(core_sweep PRIVATE rwtacho_core rwtacho_model rwtacho_test_fakes PkgConfig::CPPUTEST)
target_compile_options(core_sweep PRIVATE ${RWTACHO_HOST_WARNINGS})
add_test(NAME core_sweep COMMAND core_sweep)
set_tests_properties(core_sweep PROPERTIES TIMEOUT 120 LABELS "core;sweep")

# Allocation guard: a plain binary (no CppUTest: its leak detector owns operator new) that
# replaces malloc/calloc/realloc/free and every global operator new/delete with counting versions
# and fails if configure/step/ISR_onEdge/ISR_onTick allocate. The second test proves the guard
# bites: the same scenario with an estimator that allocates inside step() must be caught.
# Not in sanitizer builds: ASan owns malloc there (and checks the heap itself).
if(NOT RWTACHO_SANITIZE)
  add_executable(core_alloc_guard alloc_guard.cpp)
  target_link_libraries(core_alloc_guard PRIVATE rwtacho_core rwtacho_model)
  target_compile_options(core_alloc_guard PRIVATE ${RWTACHO_HOST_WARNINGS} -fno-builtin)
  add_test(NAME core_alloc_guard COMMAND core_alloc_guard)
  add_test(NAME core_alloc_guard_detects_allocation COMMAND core_alloc_guard --inject-allocating-estimator)
  set_tests_properties(core_alloc_guard core_alloc_guard_detects_allocation PROPERTIES LABELS "core;checks")
endif()
