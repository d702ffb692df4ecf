# The tacho firmware demo on the MPS2-AN386 (README "Firmware demo"): two images of one program,
#   tacho_demo        the monitor configured for the wheel's misplacement (theta_e 1.5 deg)
#   tacho_demo_ideal  the same wheel, the monitor configured for an ideal tacho (theta_e 0)
# built with the flight flags and linked with every allocator wrapped and no wrapper defined
# (any heap use is an undefined reference: the build fails).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(${CMAKE_CURRENT_SOURCE_DIR}/demo_wheel.cmake)

add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/wheel_edges.cpp
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/wheel_edges.py --rpm-milli ${RWTACHO_DEMO_RPM_MILLI}
          --pulses ${RWTACHO_DEMO_PULSES} --offsets-mdeg ${RWTACHO_DEMO_OFFSETS_MDEG}
          --start-mdeg ${RWTACHO_DEMO_START_MDEG} --seconds ${RWTACHO_DEMO_SECONDS}
          --clock-hz ${RWTACHO_DEMO_CLOCK_HZ} --out ${CMAKE_CURRENT_BINARY_DIR}/wheel_edges.cpp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wheel_edges.py ${CMAKE_CURRENT_SOURCE_DIR}/demo_wheel.cmake
  COMMENT "wheel_edges.py: the demo wheel's edge table")

add_library(rwtacho_demo_common OBJECT channel.cpp text_line.cpp telemetry_text.cpp
                                       ${CMAKE_CURRENT_BINARY_DIR}/wheel_edges.cpp)
target_include_directories(rwtacho_demo_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rwtacho_demo_common PUBLIC rwtacho_core rwtacho_platform)
rwtacho_flight_target(rwtacho_demo_common)

include(${PROJECT_SOURCE_DIR}/src/firmware/no_heap_link.cmake)

function(rwtacho_demo_image name ideal)
  add_executable(${name} main.cpp)
  target_compile_definitions(${name} PRIVATE RWTACHO_DEMO_IDEAL=${ideal} RWTACHO_DEMO_SAMPLES=${RWTACHO_DEMO_SAMPLES}U
                                             RWTACHO_DEMO_THETA_E_MDEG=${RWTACHO_DEMO_THETA_E_MDEG}U)
  target_link_libraries(${name} PRIVATE rwtacho_demo_common rwtacho_core rwtacho_model rwtacho_platform
                                        rwtacho_cortex_m_runtime rwtacho_cortex_m_semihosting)
  target_link_options(${name} PRIVATE --specs=nano.specs --specs=nosys.specs ${ARGN})
  rwtacho_flight_target(${name})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
endfunction()
rwtacho_demo_image(tacho_demo 0 ${RWTACHO_NO_HEAP_LINK})
rwtacho_demo_image(tacho_demo_ideal 1 ${RWTACHO_NO_HEAP_LINK})
