# Linux backends beside the selected platform: SocketCAN (hal::CanPort). Host builds on Linux only.
add_library(rwtacho_socketcan STATIC socketcan_port.cpp)
target_include_directories(rwtacho_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rwtacho_socketcan PUBLIC rwtacho_hal)
rwtacho_host_target(rwtacho_socketcan)
