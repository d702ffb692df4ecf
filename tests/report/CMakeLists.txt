# The HTML report (issue 14) in a real browser: headless Chromium loads the page `rwtacho analyze
# --report` writes. One ctest per test method; exit code 77 (a loud SKIP) only when chromium is
# not installed (scripts/setup.sh --tests installs it).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "python3 not found: tests/report skipped")
  return()
endif()
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py)
# the page is made once (a fixture) and every Report test reads it
set(_page ${CMAKE_CURRENT_BINARY_DIR}/page)
add_test(NAME report.clean_page COMMAND ${CMAKE_COMMAND} -E rm -rf ${_page})
add_test(NAME report.page COMMAND ${Python3_EXECUTABLE} ${_script} $<TARGET_FILE:rwtacho> --make-page ${_page})
set_tests_properties(report.clean_page PROPERTIES LABELS "report" FIXTURES_SETUP report_clean)
set_tests_properties(report.page PROPERTIES LABELS "report" TIMEOUT 300 FIXTURES_SETUP report_page
                                            FIXTURES_REQUIRED report_clean)
rwtacho_python_tests(report ${_script} LABELS report TIMEOUT 300 SKIP_RETURN_CODE 77
                     PROPERTIES FIXTURES_REQUIRED report_page ENVIRONMENT "RWTACHO_REPORT_DIR=${_page}")
