# Accuracy benchmark of the speed estimators (docs/accuracy.md). Host program; the full sweep is
# run by hand (scripts/accuracy.sh), CI runs the smoke subset.
add_executable(accuracy_bench accuracy_bench.cpp)
target_include_directories(accuracy_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(accuracy_bench PRIVATE rwtacho_core rwtacho_model)
target_compile_options(accuracy_bench PRIVATE ${RWTACHO_HOST_WARNINGS})
add_test(NAME accuracy_smoke COMMAND accuracy_bench --smoke --out ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(accuracy_smoke PROPERTIES LABELS "accuracy" TIMEOUT 120)
