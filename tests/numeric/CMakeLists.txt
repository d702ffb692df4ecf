# The analysis' numerics (GoogleTest): the power spectrum, the normal equations, the 1-D maximisers.
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(numeric_tests test_fft.cpp test_linalg.cpp test_optimize.cpp)
target_link_libraries(numeric_tests PRIVATE rwtacho_numeric GTest::gtest GTest::gtest_main)
rwtacho_host_target(numeric_tests)
gtest_discover_tests(numeric_tests TEST_PREFIX "numeric." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "numeric" TIMEOUT 30)
