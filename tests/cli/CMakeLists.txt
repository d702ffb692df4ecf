# CLI suites: black-box tests of the built `rwtacho` binary (python3 standard library only), one
# ctest per test method so failures are named. Each script lists its own tests (--list).
set(_main ${CMAKE_CURRENT_SOURCE_DIR}/cli_main.py)
rwtacho_python_tests(cli ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py LABELS cli TIMEOUT 600 DEPENDS ${_main})
rwtacho_python_tests(cli.analyze ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_analyze.py LABELS cli TIMEOUT 600 DEPENDS ${_main})
rwtacho_python_tests(cli.analyze_env ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_analyze_env.py LABELS cli TIMEOUT 600
                     DEPENDS ${_main})
rwtacho_python_tests(cli.can_decode ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_can_decode.py LABELS cli can TIMEOUT 300
                     DEPENDS ${_main})
