# Model suite (GoogleTest): the paper's tables and examples, the forward model, property tests.
# One file per module: test_paper_section2x.cpp (the paper's examples and tables, section by
# section), test_region_bruteforce.cpp (Tables 4/6/8 by exhaustive enumeration),
# test_forward_model.cpp, test_properties.cpp (seeded random sweeps), test_equations.cpp
# (Table 1 and the identities of eqs 1-10).
find_package(GTest REQUIRED)
add_executable(model_tests
  test_equations.cpp
  test_paper_section21.cpp
  test_paper_section22.cpp
  test_paper_section23.cpp
  test_region_bruteforce.cpp
  test_forward_model.cpp
  test_properties.cpp
)
target_include_directories(model_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(model_tests PRIVATE rwtacho_model GTest::gtest GTest::gtest_main)
rwtacho_host_target(model_tests)
include(GoogleTest)
gtest_discover_tests(model_tests TEST_PREFIX "model." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "model" TIMEOUT 120)
