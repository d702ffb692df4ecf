# The tutorials run as written: every sh block, in a fresh copy of the repository.
add_test(NAME docs.tutorial_analysis_loop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_tutorial.sh ${PROJECT_SOURCE_DIR} docs/tutorial-analysis-loop.md)
set_tests_properties(docs.tutorial_analysis_loop PROPERTIES LABELS "docs" TIMEOUT 1500)
