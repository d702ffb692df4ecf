# The tutorials run as written: every sh block, in a fresh copy of the repository. They share
# the copy and its build (run_tutorial.sh resets the sources between them), so the second costs
# an incremental build, not a fresh one.
add_test(NAME docs.tutorials
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_tutorial.sh ${PROJECT_SOURCE_DIR} docs/tutorial-analysis-loop.md
                 docs/tutorial-pulse-effect.md)
set_tests_properties(docs.tutorials PROPERTIES LABELS "docs" TIMEOUT 1800)
