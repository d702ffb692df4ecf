# libFuzzer targets (preset host-fuzz: clang, ASan + UBSan), one per parser of outside input.
# Each has a seed corpus in corpus/<target>/ (regression inputs included: tests/fuzz/README.md).
#   fuzz.<target>.replay   every corpus input once (label fuzz)
#   fuzz.<target>.run      RWTACHO_FUZZ_SECONDS of fuzzing from the corpus (labels fuzz, fuzz_run)
if(NOT RWTACHO_FUZZ)
  return()
endif()
set(RWTACHO_FUZZ_SECONDS 15 CACHE STRING "Seconds of fuzzing per target in the fuzz.*.run tests")
set(RWTACHO_FUZZ_SEED 0 CACHE STRING "libFuzzer -seed of the fuzz.*.run tests (0: a new seed each run)")
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
add_custom_target(fuzz_all)

function(rwtacho_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  rwtacho_host_target(${name})
  add_dependencies(fuzz_all ${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
  add_test(NAME fuzz.${name}.replay COMMAND ${name} -runs=0 -artifact_prefix=${work}/artifacts/ ${corpus}/${name})
  set_tests_properties(fuzz.${name}.replay PROPERTIES LABELS "fuzz" TIMEOUT 120)
  # new inputs go to the build tree's corpus; the repository's corpus is read only
  add_test(NAME fuzz.${name}.run
           COMMAND ${name} -max_total_time=${RWTACHO_FUZZ_SECONDS} -max_len=4096 -timeout=10 -rss_limit_mb=1536
                   -print_final_stats=1 -seed=${RWTACHO_FUZZ_SEED} -artifact_prefix=${work}/artifacts/ ${work}/corpus ${corpus}/${name})
  set_tests_properties(fuzz.${name}.run PROPERTIES LABELS "fuzz;fuzz_run" TIMEOUT 300)
endfunction()

rwtacho_fuzz_target(fuzz_count_log LIBS rwtacho_io)
rwtacho_fuzz_target(fuzz_effect_spec LIBS rwtacho_effects)
# the simulate command's own request builder (and the truth it records, from the analysis)
rwtacho_fuzz_target(fuzz_offsets SOURCES ${PROJECT_SOURCE_DIR}/src/cli/cmd_simulate.cpp ${PROJECT_SOURCE_DIR}/src/cli/sim_truth.cpp
                    LIBS rwtacho_cli_args rwtacho_analysis rwtacho_sim rwtacho_effects rwtacho_io rwtacho_core rwtacho_model)
rwtacho_fuzz_target(fuzz_cli_args LIBS rwtacho_cli_args)
# the inputs of the CAN tools and of the capture readers
rwtacho_fuzz_target(fuzz_candump LIBS rwtacho_can)
rwtacho_fuzz_target(fuzz_can_frames LIBS rwtacho_can_proto)
rwtacho_fuzz_target(fuzz_vcd LIBS rwtacho_io)
# a telemetry export read through a --columns mapping
rwtacho_fuzz_target(fuzz_column_map LIBS rwtacho_io)
rwtacho_fuzz_target(fuzz_sigrok LIBS rwtacho_io)
