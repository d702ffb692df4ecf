# The wheel simulator and its HAL backends (simulated time, real time).
add_library(rwtacho_sim STATIC simulator.cpp sim_hal.cpp flight_node.cpp)
add_library(rwtacho::sim ALIAS rwtacho_sim)
target_include_directories(rwtacho_sim PUBLIC ${PROJECT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(rwtacho_sim PUBLIC rwtacho_effects rwtacho_model rwtacho_core rwtacho_hal Threads::Threads)
rwtacho_host_target(rwtacho_sim)
