# One folder per platform; RWTACHO_PLATFORM (checked in the top-level CMakeLists.txt) picks one.
# Each folder defines the library rwtacho_platform implementing platform.hpp.
# Bare-metal Cortex-M images (firmware, the core's suite on emulated targets) share one runtime.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic" AND CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  add_subdirectory(runtime/cortex_m)
endif()
add_subdirectory(${RWTACHO_PLATFORM})
target_include_directories(rwtacho_platform PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rwtacho_platform PUBLIC rwtacho_hal)
add_library(rwtacho::platform ALIAS rwtacho_platform)
# Linux backends usable by host tools whatever the platform (the CAN nodes: rwtacho wheel/fsw/record).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND RWTACHO_BUILD_HOST_TOOLS)
  add_subdirectory(linux)
endif()
