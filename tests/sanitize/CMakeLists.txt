# The analysis's hidden-effect sweep at reduced size (label sanitize_reduced, every host preset):
# under ASan + UBSan it stands in for the full-size sweeps of tests/analysis, which run in
# host-release only (docs/reliability.md, "ASan selection"; scripts/ci/sanitize.sh).
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(sanitize_reduced_tests test_hidden_effects_reduced.cpp)
target_link_libraries(sanitize_reduced_tests PRIVATE rwtacho_analysis rwtacho_sim rwtacho_effects GTest::gtest
                                                     GTest::gtest_main)
rwtacho_host_target(sanitize_reduced_tests)
gtest_discover_tests(sanitize_reduced_tests TEST_PREFIX "sanitize_reduced." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS "sanitize_reduced" TIMEOUT 600)
