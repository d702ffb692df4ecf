# Reliability suite: real processes killed at random points, a full disk, signals, huge and
# hostile inputs (test_reliability.py, python3 standard library only), one ctest per test method.
# Figures: docs/reliability.md.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "python3 not found: tests/reliability skipped")
  return()
endif()
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/test_reliability.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_script})
execute_process(COMMAND ${Python3_EXECUTABLE} ${_script} --list
                OUTPUT_VARIABLE _tests OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "tests/reliability/test_reliability.py --list failed")
endif()
string(REPLACE "\n" ";" _tests "${_tests}")
foreach(t IN LISTS _tests)
  add_test(NAME reliability.${t} COMMAND ${Python3_EXECUTABLE} ${_script} $<TARGET_FILE:rwtacho> ${t})
  set_tests_properties(reliability.${t} PROPERTIES LABELS "reliability" TIMEOUT 600)
  # the huge-input test holds a 10-million-sample log: not two at once on a 2-core CI machine
  if(t MATCHES "^HugeInputs")
    set_tests_properties(reliability.${t} PROPERTIES RUN_SERIAL ON)
  endif()
endforeach()
