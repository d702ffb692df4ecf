# The CAN protocol (include/rwtacho/can/): one table -> encoders/decoders and the DBC.
#   rwtacho_can_proto  heap-free, float-free: table, signal codec, sequence accounting, telemetry frames,
#                      the node's tick-timing measurement, edge events as edge-ring entries, the
#                      count at a tick's instant on the wheel's clock (TEL_EDGES)
#   rwtacho_can        host: the DBC writer, candump -L logs and their decoding into count logs
#   rwtacho_dbcgen     prints the DBC (docs/rwtacho.dbc)
add_library(rwtacho_can_proto STATIC protocol.cpp signal_codec.cpp sequence.cpp telemetry_frames.cpp tick_timing.cpp
                                     edge_events.cpp edge_neighbours.cpp wheel_clock.cpp)
target_include_directories(rwtacho_can_proto PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(rwtacho_can_proto PUBLIC rwtacho_hal rwtacho_core)
rwtacho_host_target(rwtacho_can_proto)

add_library(rwtacho_can STATIC dbc_writer.cpp doc_writer.cpp candump_log.cpp candump_count_log.cpp sample_boundaries.cpp
                        wheel_count_log.cpp)
target_link_libraries(rwtacho_can PUBLIC rwtacho_can_proto rwtacho_io)
rwtacho_host_target(rwtacho_can)

add_executable(rwtacho_dbcgen dbc_gen_main.cpp)
target_link_libraries(rwtacho_dbcgen PRIVATE rwtacho_can)
rwtacho_host_target(rwtacho_dbcgen)
