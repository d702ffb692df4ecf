# hal/: contracts only (interfaces with calling context, blocking, units and return convention).
add_library(rwtacho_hal INTERFACE)
add_library(rwtacho::hal ALIAS rwtacho_hal)
target_include_directories(rwtacho_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# Not part of any program: one minimal statically allocated backend per contract, compiled with
# the flight profile, so the flight-rule symbol check sees what each contract costs on this target
# (vtables, destructors: tests/checks/hal_contracts.cpp, ctest checks_symbols_hal, cross_build.sh).
add_library(rwtacho_hal_contracts OBJECT ${PROJECT_SOURCE_DIR}/tests/checks/hal_contracts.cpp)
target_link_libraries(rwtacho_hal_contracts PRIVATE rwtacho_hal)
rwtacho_flight_target(rwtacho_hal_contracts)
