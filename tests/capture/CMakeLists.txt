# Capture suites (issue 14): `rwtacho analyze` on sigrok sessions and VCD files written by an
# independent script and by sigrok-cli, and the HTML report in headless Chromium. One ctest per
# test method; exit code 77 (a loud SKIP) only when sigrok-cli or chromium is not installed.
rwtacho_python_tests(capture ${CMAKE_CURRENT_SOURCE_DIR}/test_capture.py LABELS capture TIMEOUT 300 SKIP_RETURN_CODE 77)
