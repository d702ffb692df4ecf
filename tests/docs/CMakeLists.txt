# The tutorials run as written: every sh block, in a fresh copy of the repository. They share
# the copy and its build (run_tutorial.sh resets the sources between them), so the second costs
# an incremental build, not a fresh one.
add_test(NAME docs.tutorials
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_tutorial.sh ${PROJECT_SOURCE_DIR} docs/tutorial-analysis-loop.md
                 docs/tutorial-pulse-effect.md)
# COST: the longest host test: ctest -j starts it first, not last alone (docs/ci.md)
set_tests_properties(docs.tutorials PROPERTIES LABELS "docs" TIMEOUT 1800 COST 200)
# The copy lives in this build tree. When this build has a compiler launcher (scripts/test.sh:
# ccache, its cache in build/ccache, base_dir the repository, hash_dir off), the copy's own
# `cmake --preset host-release` starts with the same launcher (CMake reads the environment
# variable on the first configure): its compiles, the same as this build's relative to the build
# directory, are cache hits. The tutorials' commands are unchanged; without a launcher, nothing
# changes but where the copy lives.
set(_tutorial_env "RWTACHO_TUTORIAL_PARENT=${CMAKE_BINARY_DIR}")
foreach(_lang IN ITEMS C CXX)
  if(CMAKE_${_lang}_COMPILER_LAUNCHER)
    string(REPLACE ";" "\\;" _launcher "${CMAKE_${_lang}_COMPILER_LAUNCHER}")
    list(APPEND _tutorial_env "CMAKE_${_lang}_COMPILER_LAUNCHER=${_launcher}")
  endif()
endforeach()
set_tests_properties(docs.tutorials PROPERTIES ENVIRONMENT "${_tutorial_env}")
# the same hand-over, checked in a second on a one-block tutorial (check_tutorial_env.sh)
add_test(NAME docs.tutorial_env
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_tutorial_env.sh ${CMAKE_CURRENT_SOURCE_DIR}/run_tutorial.sh
                 ${CMAKE_BINARY_DIR} ${CMAKE_CXX_COMPILER_LAUNCHER})
set_tests_properties(docs.tutorial_env PROPERTIES LABELS "docs" TIMEOUT 60 ENVIRONMENT "${_tutorial_env}")
