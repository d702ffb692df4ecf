add_executable(rwtacho main.cpp args.cpp input_log.cpp sim_truth.cpp cmd_simulate.cpp cmd_analyze.cpp cmd_demo.cpp)
target_link_libraries(rwtacho PRIVATE rwtacho_analysis rwtacho_sim rwtacho_effects rwtacho_io rwtacho_core rwtacho_model)
rwtacho_host_target(rwtacho)
