# Reliability suite: real processes killed at random points, a full disk, signals, huge and
# hostile inputs (test_reliability.py, python3 standard library only), one ctest per test method.
# Figures: docs/reliability.md.
rwtacho_python_tests(reliability ${CMAKE_CURRENT_SOURCE_DIR}/test_reliability.py LABELS reliability TIMEOUT 600
                     OUT_TESTS _tests)
# the huge-input test holds a 10-million-sample log: not two at once on a 2-core CI machine
foreach(t IN LISTS _tests)
  if(t MATCHES "^reliability[.]HugeInputs")
    set_tests_properties(${t} PROPERTIES RUN_SERIAL ON)
  endif()
  if(t MATCHES "^reliability[.]KilledWriters")
    set_tests_properties(${t} PROPERTIES COST 10)  # 5-15 s each: started early (docs/ci.md)
  endif()
endforeach()
