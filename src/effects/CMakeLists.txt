# Physical effects: shared by the simulator (forward models) and the analysis (fits).
add_library(rwtacho_effects STATIC
  params.cpp
  trajectory.cpp
  registry.cpp
  nonuniformity.cpp
  acceleration.cpp
  speed_ripple.cpp
  sampling_jitter.cpp
  edge_effects.cpp
  counter_width.cpp
)
add_library(rwtacho::effects ALIAS rwtacho_effects)
target_include_directories(rwtacho_effects PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(rwtacho_effects PUBLIC rwtacho_model rwtacho_io rwtacho_numeric)
rwtacho_host_target(rwtacho_effects)
