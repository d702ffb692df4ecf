# CAN protocol suites (GoogleTest, host): the table, the codec, sequence accounting, telemetry
# reassembly and bad frames, candump -L logs, the committed DBC, and the DBC checked by
# independent decoders (canmatrix + python-can). The tests on a real bus run in the VM
# (tests/vm, scripts/ci/can-vm.sh).
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(can_tests
  test_signal_codec.cpp
  test_sequence.cpp
  test_telemetry_frames.cpp
  test_telemetry_wire.cpp
  test_wheel_count_log.cpp
  test_candump_log.cpp
  test_candump_count_log.cpp
  test_dbc.cpp
  test_tick_timing.cpp
  test_edge_events.cpp
  test_edge_neighbours.cpp
  test_sample_boundaries.cpp
)
target_link_libraries(can_tests PRIVATE rwtacho_can GTest::gtest GTest::gtest_main)
target_compile_definitions(can_tests PRIVATE RWTACHO_DBC_PATH="${PROJECT_SOURCE_DIR}/docs/rwtacho.dbc"
                                            RWTACHO_PROTOCOL_DOC_PATH="${PROJECT_SOURCE_DIR}/docs/can-protocol.md")
rwtacho_host_target(can_tests)
gtest_discover_tests(can_tests TEST_PREFIX "can." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "can" TIMEOUT 30)

# VM test 14's bus made here (bus_bench.hpp), and whether that test's configuration (its speeds,
# TICKS, TS) lets the analysis name nonuniformity with strong evidence at any phase
add_executable(can_bus_bench bus_bench_main.cpp)
target_link_libraries(can_bus_bench PRIVATE rwtacho_can)
rwtacho_host_target(can_bus_bench)
add_test(NAME can.vm14_evidence
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/check_vm14_evidence.sh $<TARGET_FILE:rwtacho>
                 $<TARGET_FILE:can_bus_bench> ${PROJECT_SOURCE_DIR}/tests/vm/14_telemetry_grid.sh)
set_tests_properties(can.vm14_evidence PROPERTIES LABELS "can" TIMEOUT 120)
# the progressive start on a log whose first block fits a near-alias speed as well (611 rpm)
add_test(NAME can.alias_start
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/check_alias_start.sh $<TARGET_FILE:rwtacho>
                 $<TARGET_FILE:can_bus_bench>)
set_tests_properties(can.alias_start PROPERTIES LABELS "can" TIMEOUT 60)

add_executable(can_vectors can_vectors.cpp)
target_link_libraries(can_vectors PRIVATE rwtacho_can)
rwtacho_host_target(can_vectors)
add_test(NAME can.dbc_independent_decoder
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc.py $<TARGET_FILE:can_vectors>
                 ${PROJECT_SOURCE_DIR}/docs/rwtacho.dbc ${CMAKE_CURRENT_BINARY_DIR}/dbc_check)
set_tests_properties(can.dbc_independent_decoder PROPERTIES LABELS "can" TIMEOUT 60)
