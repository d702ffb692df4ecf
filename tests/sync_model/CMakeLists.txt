# Host preemption model (GoogleTest, host only): the real sync.hpp protocols, TickLatch and
# PulseCounter under every schedule of one read against 1..5 interrupt writes
# (preemption_model.hpp). Figures: docs/reliability.md.
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(sync_model_tests test_sync_model.cpp)
target_link_libraries(sync_model_tests PRIVATE rwtacho_core GTest::gtest GTest::gtest_main)
rwtacho_host_target(sync_model_tests)
gtest_discover_tests(sync_model_tests TEST_PREFIX "sync_model." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS "sync_model;reliability" TIMEOUT 120)
