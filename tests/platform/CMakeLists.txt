# The platform backends (GoogleTest), for the platform this build selects.
if(RWTACHO_PLATFORM STREQUAL "host")
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(platform_tests test_host_tick.cpp)
  target_link_libraries(platform_tests PRIVATE rwtacho_platform rwtacho_hal GTest::gtest GTest::gtest_main)
  rwtacho_host_target(platform_tests)
  gtest_discover_tests(platform_tests TEST_PREFIX "platform." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "platform" TIMEOUT 30)
endif()
