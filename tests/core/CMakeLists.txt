# Flight-core suite (CppUTest): the suite that also runs on emulated targets. CppUTest comes from
# Debian's package; its CMake config is broken (points at /usr/lib/include), pkg-config works.
# One test file per module; every property test is seeded (tests/core/test_support.hpp).
# A cross build names a CppUTest built for its target (scripts/ci/cpputest.sh) with
# RWTACHO_CPPUTEST_PREFIX.
set(RWTACHO_CPPUTEST_PREFIX "" CACHE PATH "CppUTest built for the target (include/, lib/); empty: pkg-config")
if(RWTACHO_CPPUTEST_PREFIX)
  set(RWTACHO_CPPUTEST_LIB ${RWTACHO_CPPUTEST_PREFIX}/lib/libCppUTest.a)
  if(NOT EXISTS ${RWTACHO_CPPUTEST_LIB})
    message(FATAL_ERROR "RWTACHO_CPPUTEST_PREFIX=${RWTACHO_CPPUTEST_PREFIX} has no lib/libCppUTest.a: build it "
                        "for this target with scripts/ci/cpputest.sh TOOLCHAIN_FILE PREFIX (scripts/ci/cross.sh does)")
  endif()
  add_library(rwtacho_cpputest INTERFACE)
  target_include_directories(rwtacho_cpputest SYSTEM INTERFACE ${RWTACHO_CPPUTEST_PREFIX}/include)
  target_link_libraries(rwtacho_cpputest INTERFACE ${RWTACHO_CPPUTEST_LIB})
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)
  add_library(rwtacho_cpputest INTERFACE)
  target_link_libraries(rwtacho_cpputest INTERFACE PkgConfig::CPPUTEST)
endif()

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
  test_wide_fast_path.cpp
  test_narrow_div.cpp
  test_speed_task_capture.cpp
  test_dead_pulse_decidability.cpp
)
target_link_libraries(core_tests PRIVATE rwtacho_core rwtacho_model rwtacho_test_fakes rwtacho_cpputest)
target_compile_options(core_tests PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${RWTACHO_HOST_WARNINGS}>)
if(TARGET rwtacho_cortex_m_semihosting)
  # bare metal: the Cortex-M runtime (vector table, reset, linker script), argv and exit status
  # through semihosting, newlib's console and heap through rdimon (QEMU: tests/core/run_qemu_system.sh)
  enable_language(C)
  target_sources(core_tests PRIVATE bare_metal_dso_handle.c)
  target_link_libraries(core_tests PRIVATE rwtacho_cortex_m_runtime rwtacho_cortex_m_semihosting)
  target_link_options(core_tests PRIVATE --specs=rdimon.specs)
  target_compile_definitions(core_tests PRIVATE RWTACHO_TARGET_SEMIHOSTING=1)
endif()
add_test(NAME core_tests COMMAND core_tests -v)
if(CMAKE_CROSSCOMPILING)
  # under an emulator (cmake/RwtachoEmulator.cmake); 77: the emulator is not installed (loud SKIP)
  set_tests_properties(core_tests PROPERTIES TIMEOUT 900 LABELS "core;target" SKIP_RETURN_CODE 77)
  # the runner's failure reaches ctest through the emulator: a filter that runs nothing is a
  # CppUTest error, so this must exit non-zero (a wrapper that lost the status would pass it)
  add_test(NAME core_tests_failure_reaches_ctest COMMAND core_tests -sg NoSuchTestGroup)
  set_tests_properties(core_tests_failure_reaches_ctest PROPERTIES TIMEOUT 300 LABELS "core;target"
                       WILL_FAIL TRUE SKIP_RETURN_CODE 77)
else()
  set_tests_properties(core_tests PROPERTIES TIMEOUT 60 LABELS "core")
endif()

# The same fault and healthy-wheel properties with RWTACHO_SWEEP_SCALE times the wheels, host only
# (the target suite above keeps its runtime modest).
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(core_sweep main.cpp test_fault_property.cpp test_healthy_sweep.cpp test_speed_task_capture.cpp)
  target_compile_definitions(core_sweep PRIVATE RWTACHO_SWEEP_SCALE=40)
  target_link_libraries(core_sweep PRIVATE rwtacho_core rwtacho_model rwtacho_test_fakes rwtacho_cpputest)
  target_compile_options(core_sweep PRIVATE ${RWTACHO_HOST_WARNINGS})
  add_test(NAME core_sweep COMMAND core_sweep)
  set_tests_properties(core_sweep PROPERTIES TIMEOUT 120 LABELS "core;sweep")
endif()

# Allocation guard: a plain binary (no CppUTest: its leak detector owns operator new) that
# replaces malloc/calloc/realloc/free and every global operator new/delete with counting versions
# and fails if configure/step/ISR_onEdge/ISR_onTick allocate. The second test proves the guard
# bites: the same scenario with an estimator that allocates inside step() must be caught.
# Not in sanitizer builds: ASan owns malloc there (and checks the heap itself). Linux only (glibc's
# __libc_malloc), on the host and under qemu-user.
if(NOT RWTACHO_SANITIZE AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_executable(core_alloc_guard alloc_guard.cpp)
  target_link_libraries(core_alloc_guard PRIVATE rwtacho_core rwtacho_model)
  target_compile_options(core_alloc_guard PRIVATE ${RWTACHO_HOST_WARNINGS} -fno-builtin)
  add_test(NAME core_alloc_guard COMMAND core_alloc_guard)
  add_test(NAME core_alloc_guard_detects_allocation COMMAND core_alloc_guard --inject-allocating-estimator)
  set_tests_properties(core_alloc_guard core_alloc_guard_detects_allocation PROPERTIES LABELS "core;checks")
endif()
