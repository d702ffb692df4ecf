# Simulator suites (GoogleTest): the paper's tables through the simulator, agreement with the
# model's exact forward model, every effect's signature, trajectory inversion, planning errors,
# reproducibility, and the HAL backends (simulated bench + flight node, real-time edge source).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(sim_tests
  test_paper_tables.cpp
  test_simulator.cpp
  test_effects.cpp
  test_trajectory.cpp
  test_sim_hal.cpp
)
target_link_libraries(sim_tests PRIVATE rwtacho_sim rwtacho_effects rwtacho_model rwtacho_io rwtacho_platform
                                        GTest::gtest GTest::gtest_main)
target_include_directories(sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sim_tests PRIVATE RWTACHO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
rwtacho_host_target(sim_tests)
# Temporary files of the suites go to the build tree, not a /tmp shared with other builds.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
gtest_discover_tests(sim_tests TEST_PREFIX "sim." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "sim" ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp" TIMEOUT 60)

# Complexity without timing: callgrind counts the instructions of simulate() for a day of samples
# at 60 and at 6000 rpm (100x the edges); the fast path must cost the same per sample.
add_executable(sim_cost_probe cost_probe.cpp)
target_link_libraries(sim_cost_probe PRIVATE rwtacho_sim rwtacho_effects rwtacho_model)
rwtacho_host_target(sim_cost_probe)
find_program(RWTACHO_VALGRIND valgrind)
find_package(Python3 COMPONENTS Interpreter)
if(RWTACHO_VALGRIND AND Python3_Interpreter_FOUND AND NOT RWTACHO_SANITIZE)
  add_test(NAME sim.FastPathInstructionCountIndependentOfSpeed
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_fast_path_cost.py
                   ${RWTACHO_VALGRIND} $<TARGET_FILE:sim_cost_probe>)
  set_tests_properties(sim.FastPathInstructionCountIndependentOfSpeed PROPERTIES TIMEOUT 120 LABELS "sim;checks")
endif()

if(RWTACHO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
