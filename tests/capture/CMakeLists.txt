# Capture suites (issue 14): `rwtacho analyze` on sigrok sessions and VCD files written by an
# independent script and by sigrok-cli, and the HTML report in headless Chromium. One ctest per
# test method; exit code 77 (a loud SKIP) only when sigrok-cli or chromium is not installed.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "python3 not found: tests/capture skipped")
  return()
endif()
foreach(_suite IN ITEMS test_capture)
  set(_script ${CMAKE_CURRENT_SOURCE_DIR}/${_suite}.py)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_script})
  execute_process(COMMAND ${Python3_EXECUTABLE} ${_script} --list
                  OUTPUT_VARIABLE _tests OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "tests/capture/${_suite}.py --list failed")
  endif()
  string(REPLACE "\n" ";" _tests "${_tests}")
  foreach(t IN LISTS _tests)
    add_test(NAME capture.${t} COMMAND ${Python3_EXECUTABLE} ${_script} $<TARGET_FILE:rwtacho> ${t})
    set_tests_properties(capture.${t} PROPERTIES LABELS "capture" TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
endforeach()
