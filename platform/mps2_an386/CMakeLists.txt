# platform/mps2_an386: the Arm MPS2 board with the AN386 image (Cortex-M4), the board QEMU
# emulates as `-M mps2-an386`. Time base on the dual timer, the sampling tick on APB timer 0, the
# tacho edge input (replayed in QEMU) on APB timer 1, telemetry on UART 0. Vector table, reset and
# linker script: platform/runtime/cortex_m, with the board's memory (4 MiB at 0x0, 4 MiB at
# 0x20000000: the defaults there).
if(NOT (CMAKE_SYSTEM_NAME STREQUAL "Generic" AND CMAKE_SYSTEM_PROCESSOR STREQUAL "arm"))
  message(FATAL_ERROR "RWTACHO_PLATFORM=mps2_an386 is a bare-metal Cortex-M4 board: configure with "
                      "toolchains/arm-none-eabi-cortex-m4f.cmake (the cortex-m4f preset), not ${CMAKE_SYSTEM_NAME}")
endif()
add_library(rwtacho_platform STATIC mps2_platform.cpp time_base.cpp sampling_tick.cpp edge_replay.cpp cmsdk_uart.cpp)
target_include_directories(rwtacho_platform PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${PROJECT_SOURCE_DIR}/platform/stub)
rwtacho_flight_target(rwtacho_platform)
