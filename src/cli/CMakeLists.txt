# The argument parser is a library of its own and the subcommands another, so that the fuzz
# targets (tests/fuzz) reach the same code as the binary; main.cpp only dispatches.
add_library(rwtacho_cli_args STATIC args.cpp)
target_include_directories(rwtacho_cli_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rwtacho_cli_args PUBLIC rwtacho_io)
rwtacho_host_target(rwtacho_cli_args)
add_library(rwtacho_cli STATIC input_log.cpp sim_truth.cpp cmd_simulate.cpp cmd_analyze.cpp cmd_demo.cpp)
target_link_libraries(rwtacho_cli PUBLIC rwtacho_cli_args rwtacho_analysis rwtacho_sim rwtacho_effects rwtacho_io
                                         rwtacho_core rwtacho_model)
rwtacho_host_target(rwtacho_cli)
add_executable(rwtacho main.cpp)
target_link_libraries(rwtacho PRIVATE rwtacho_cli)
rwtacho_host_target(rwtacho)
