# Model suite (GoogleTest): the paper's tables and examples, the forward model, property tests.
find_package(GTest REQUIRED)
add_executable(model_tests
  test_equations.cpp
)
target_link_libraries(model_tests PRIVATE rwtacho_model GTest::gtest GTest::gtest_main)
rwtacho_host_target(model_tests)
include(GoogleTest)
gtest_discover_tests(model_tests DISCOVERY_MODE PRE_TEST)
