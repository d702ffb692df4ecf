# File-format suites (GoogleTest): the count-log contract reader/writer, the CSV helpers, number
# parsing and atomic file replacement. Every malformed input must give FILE:LINE: message.
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(io_tests
  test_count_log.cpp
  test_csv.cpp
  test_numbers.cpp
  test_atomic_file.cpp
  test_interrupt_cleanup.cpp
  test_unique_temporary.cpp
  test_capture_readers.cpp
  test_column_map.cpp
  test_message_text.cpp
  test_line_reader.cpp
  test_json_writer.cpp
)
find_package(ZLIB REQUIRED)
target_link_libraries(io_tests PRIVATE rwtacho_io ZLIB::ZLIB GTest::gtest GTest::gtest_main)
target_compile_definitions(io_tests PRIVATE RWTACHO_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
rwtacho_host_target(io_tests)
# Temporary files of the suites go to the build tree, not a /tmp shared with other builds.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
gtest_discover_tests(io_tests TEST_PREFIX "io." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "io" ENVIRONMENT "TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp" TIMEOUT 30)
