# Analysis suite (GoogleTest): the engine, and the loop on data with hidden effects.
find_package(GTest REQUIRED)
add_executable(analysis_tests test_engine.cpp test_forward_bruteforce.cpp test_gaps.cpp test_hidden_effects.cpp
                              test_warm_terms.cpp test_fresh_start.cpp test_whole_log_refits.cpp
                              test_jitter_starts.cpp)
target_link_libraries(analysis_tests PRIVATE rwtacho_analysis rwtacho_sim rwtacho_io GTest::gtest GTest::gtest_main)
target_include_directories(analysis_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/analysis)
target_compile_definitions(analysis_tests PRIVATE RWTACHO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
rwtacho_host_target(analysis_tests)
# an effect tied to one pulse, as a user adds it: the tutorial's file compiled in (docs/tutorial-pulse-effect.md)
add_executable(pulse_slip_tests test_pulse_slips.cpp ${PROJECT_SOURCE_DIR}/docs/tutorial/chattering_magnet.cpp)
target_include_directories(pulse_slip_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/effects)
target_link_libraries(pulse_slip_tests PRIVATE rwtacho_analysis GTest::gtest GTest::gtest_main)
rwtacho_host_target(pulse_slip_tests)
# the engine's parts one by one (src/analysis/engine_impl.hpp): small inputs, seconds
add_executable(engine_parts_tests engine/test_trajectory.cpp engine/test_emission.cpp engine/test_slip_tables.cpp
               engine/test_debounce_filter.cpp engine/test_counter_unwrap.cpp engine/test_initial_fits.cpp
               engine/test_structure_fit.cpp engine/test_structure_steps.cpp engine/test_normal_cdf.cpp
               engine/test_poisson_binomial.cpp engine/test_debounce_jump.cpp
               engine/test_new_effect_slots.cpp engine/test_pulse_forward.cpp test_log_observations.cpp
               engine/test_count_slip_pmfs.cpp)
target_include_directories(engine_parts_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/analysis ${PROJECT_SOURCE_DIR}/src/effects)
target_link_libraries(engine_parts_tests PRIVATE rwtacho_analysis GTest::gtest GTest::gtest_main)
# the no-reference ranking's bound from a line's first samples (src/analysis/rank_prefix_bound.cpp)
target_sources(engine_parts_tests PRIVATE engine/test_rank_prefix_bound.cpp)
# the debounce's classes of a dead time and the bound that keeps them from a cold start (debounce.cpp)
target_sources(engine_parts_tests PRIVATE engine/test_debounce_classes.cpp)
rwtacho_host_target(engine_parts_tests)
# true beside fitted from the effects' traits, not their names (sim_truth.cpp, html_report.cpp)
add_executable(true_beside_fitted_tests test_true_beside_fitted.cpp)
target_include_directories(true_beside_fitted_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(true_beside_fitted_tests PRIVATE rwtacho_cli GTest::gtest GTest::gtest_main)
rwtacho_host_target(true_beside_fitted_tests)
# no catch-all acceptance: own gains, claims, aliases (src/analysis/diagnose.cpp), on logs written here
add_executable(acceptance_tests test_acceptance.cpp test_refit_evidence.cpp test_jitter_at_speed.cpp)
target_include_directories(acceptance_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/analysis)
target_link_libraries(acceptance_tests PRIVATE rwtacho_analysis rwtacho_io GTest::gtest GTest::gtest_main)
target_compile_definitions(acceptance_tests PRIVATE RWTACHO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
rwtacho_host_target(acceptance_tests)
# the diagnosis's parts one by one (screen_block, claim_checks, candidate_fits, ... in src/analysis) and the
# report's number format: seconds
add_executable(diagnosis_parts_tests diagnosis/test_screen_block.cpp diagnosis/test_claim_checks.cpp
                                     diagnosis/test_candidate_fits.cpp diagnosis/test_step_parts.cpp
                                     test_report_number.cpp)
target_include_directories(diagnosis_parts_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/analysis)
target_link_libraries(diagnosis_parts_tests PRIVATE rwtacho_analysis GTest::gtest GTest::gtest_main)
rwtacho_host_target(diagnosis_parts_tests)
include(GoogleTest)
gtest_discover_tests(analysis_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS analysis TIMEOUT 600)
gtest_discover_tests(pulse_slip_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS analysis TIMEOUT 600)
gtest_discover_tests(true_beside_fitted_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS analysis TIMEOUT 300)
gtest_discover_tests(engine_parts_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS analysis TIMEOUT 300)
gtest_discover_tests(acceptance_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS analysis TIMEOUT 300)
gtest_discover_tests(diagnosis_parts_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS analysis TIMEOUT 300)
if(RWTACHO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# a library effect that reads the sample history (freezing_latch) found from an independent log
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(rpm 437 1500)
    add_test(NAME analysis_freezing_latch_${rpm}rpm
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_freezing_latch.py $<TARGET_FILE:rwtacho>
                     ${CMAKE_CURRENT_BINARY_DIR}/freezing_latch ${rpm} 1000)
    set_tests_properties(analysis_freezing_latch_${rpm}rpm PROPERTIES LABELS analysis TIMEOUT 600)
  endforeach()
  # clock drift at P 36, 300 rpm: a short log fitted whole (the grid's 20 000-sample log, screened
  # on 1 000 samples, is the same fit on the screen block: about 20 s of CPU, run by hand)
  add_test(NAME analysis_short_block_drift
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_short_block_drift.py $<TARGET_FILE:rwtacho>
                   ${CMAKE_CURRENT_BINARY_DIR}/short_block_drift 1500)
  set_tests_properties(analysis_short_block_drift PROPERTIES LABELS analysis TIMEOUT 600)
  # the independent log writer's own effects (debounce, acceleration, speed ripple) and --no-ref,
  # against their physics: small logs, about 1 s of CPU
  add_test(NAME analysis_speed_logs
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_speed_logs.py
                   ${CMAKE_CURRENT_BINARY_DIR}/speed_logs)
  set_tests_properties(analysis_speed_logs PROPERTIES LABELS analysis TIMEOUT 120)
endif()
# The report's words against its own numbers (issue 15): black-box tests of `rwtacho analyze` on
# logs from an independent generator (mark_logs.py); the analyses run once as a fixture.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(_words ${CMAKE_CURRENT_SOURCE_DIR}/test_report_words.py)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_words} ${CMAKE_CURRENT_SOURCE_DIR}/mark_logs.py)
  execute_process(COMMAND ${Python3_EXECUTABLE} ${_words} --list OUTPUT_VARIABLE _wtests
                  OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "tests/analysis/test_report_words.py --list failed")
  endif()
  string(REPLACE "\n" ";" _wtests "${_wtests}")
  set(_wdir ${CMAKE_CURRENT_BINARY_DIR}/words)
  add_test(NAME analysis_words.runs COMMAND ${Python3_EXECUTABLE} ${_words} $<TARGET_FILE:rwtacho> --make ${_wdir})
  set_tests_properties(analysis_words.runs PROPERTIES LABELS "analysis;analysis_words" TIMEOUT 1200
                                                      FIXTURES_SETUP analysis_words)
  # COST: about 100 s, the second-longest host test: ctest -j starts it first (docs/ci.md)
  set_tests_properties(analysis_words.runs PROPERTIES COST 100)
  foreach(t IN LISTS _wtests)
    add_test(NAME analysis_words.${t} COMMAND ${Python3_EXECUTABLE} ${_words} $<TARGET_FILE:rwtacho> ${t})
    set_tests_properties(analysis_words.${t} PROPERTIES LABELS "analysis;analysis_words" TIMEOUT 300
                                                        FIXTURES_REQUIRED analysis_words
                                                        ENVIRONMENT "RWTACHO_WORDS_DIR=${_wdir}")
  endforeach()
endif()
