# CLI suite: black-box tests of the built `rwtacho` binary (python3 standard library only), one
# ctest per test method so failures are named. The list comes from the script itself.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "python3 not found: tests/cli skipped")
  return()
endif()
set(_cli_script ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_cli_script})
execute_process(COMMAND ${Python3_EXECUTABLE} ${_cli_script} --list
                OUTPUT_VARIABLE _cli_tests OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _cli_rc)
if(NOT _cli_rc EQUAL 0)
  message(FATAL_ERROR "tests/cli/test_cli.py --list failed")
endif()
string(REPLACE "\n" ";" _cli_tests "${_cli_tests}")
foreach(t IN LISTS _cli_tests)
  add_test(NAME cli.${t} COMMAND ${Python3_EXECUTABLE} ${_cli_script} $<TARGET_FILE:rwtacho> ${t})
  set_tests_properties(cli.${t} PROPERTIES LABELS "cli" TIMEOUT 120)
endforeach()
