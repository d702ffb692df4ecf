# rwtacho_python_tests(PREFIX SCRIPT [LABELS l...] [TIMEOUT s] [SKIP_RETURN_CODE c]
#                      [DEPENDS file...] [PROPERTIES name value...] [OUT_TESTS var])
# One ctest per test method of a python3 black-box suite: `SCRIPT --list` names the methods (run
# at configure time; the script and DEPENDS re-run configure when they change), and each becomes
# the test PREFIX.METHOD running `python3 SCRIPT <rwtacho> METHOD`. PROPERTIES are set on every
# test; OUT_TESTS receives the names made, for properties of some of them. Used by tests/cli,
# tests/capture, tests/reliability and tests/report.
function(rwtacho_python_tests prefix script)
  cmake_parse_arguments(PT "" "TIMEOUT;SKIP_RETURN_CODE;OUT_TESTS" "LABELS;DEPENDS;PROPERTIES" ${ARGN})
  find_package(Python3 COMPONENTS Interpreter)
  if(NOT Python3_Interpreter_FOUND)
    message(WARNING "python3 not found: the ${prefix} tests are not registered")
    return()
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script} ${PT_DEPENDS})
  execute_process(COMMAND ${Python3_EXECUTABLE} ${script} --list OUTPUT_VARIABLE methods
                  OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${script} --list failed")
  endif()
  string(REPLACE "\n" ";" methods "${methods}")
  set(props)
  if(PT_TIMEOUT)
    list(APPEND props TIMEOUT ${PT_TIMEOUT})
  endif()
  if(PT_SKIP_RETURN_CODE)
    list(APPEND props SKIP_RETURN_CODE ${PT_SKIP_RETURN_CODE})
  endif()
  set(made)
  foreach(m IN LISTS methods)
    add_test(NAME ${prefix}.${m} COMMAND ${Python3_EXECUTABLE} ${script} $<TARGET_FILE:rwtacho> ${m})
    set_tests_properties(${prefix}.${m} PROPERTIES LABELS "${PT_LABELS}" ${props} ${PT_PROPERTIES})
    list(APPEND made ${prefix}.${m})
  endforeach()
  if(PT_OUT_TESTS)
    set(${PT_OUT_TESTS} ${made} PARENT_SCOPE)
  endif()
endfunction()
