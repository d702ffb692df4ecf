# hal/: contracts only (interfaces with calling context, blocking, units and return convention).
add_library(rwtacho_hal INTERFACE)
add_library(rwtacho::hal ALIAS rwtacho_hal)
target_include_directories(rwtacho_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
