# The flight core: ISR counter, tick latch, sampling task, estimator and monitor.
# Flight profile: -Werror with the full warning set, no exceptions, no RTTI, and no floating
# point (-mgeneral-regs-only on x86-64, checked by tests/checks on every build).
add_library(rwtacho_core STATIC band_monitor.cpp pulse_counter.cpp speed_task.cpp
  # capture-timer estimators (T, M/T, calibrated) and pulse health
  calibrated_estimator.cpp edge_track.cpp interval_speed.cpp mt_method.cpp pulse_health.cpp pulse_positions.cpp
  t_method.cpp capture_path.cpp)
add_library(rwtacho::core ALIAS rwtacho_core)
target_include_directories(rwtacho_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(rwtacho_core PUBLIC rwtacho_hal)
rwtacho_flight_target(rwtacho_core)
