# The preemption stress firmware (issue 12, docs/reliability.md): the core's ISR entries called
# from a fast timer interrupt while the task reads and steps (main.cpp). Flight flags, allocators
# wrapped. One board file: the MPS2-AN386 (Cortex-M4F, platform/mps2_an386) or the micro:bit
# (Cortex-M0, the cortex-m0 preset's QEMU machine). preempt_stress_unsynced (not built by
# default): the same with a snapshot published without any protocol, which the stress must catch.
include(${PROJECT_SOURCE_DIR}/src/firmware/no_heap_link.cmake)
if(RWTACHO_PLATFORM STREQUAL "mps2_an386")
  set(board mps2_an386_board.cpp)
  set(default_interrupts 1000000)
  set(board_libraries rwtacho_platform)
else()
  set(board nrf51_board.cpp)
  set(default_interrupts 500000)  # the M0 step is four times longer (no divide, no 64-bit multiply)
  set(board_libraries "")
endif()
set(RWTACHO_STRESS_INTERRUPTS ${default_interrupts} CACHE STRING "Stress interrupts per run of preempt_stress")

function(rwtacho_stress_image name unsynced interrupts)
  add_executable(${name} ${ARGN} main.cpp channel.cpp stress_interrupt.cpp ${board}
                         ${PROJECT_SOURCE_DIR}/src/firmware/tacho_demo/text_line.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src/firmware/tacho_demo
                                             ${PROJECT_SOURCE_DIR}/tests/firmware/violations)
  target_compile_definitions(${name} PRIVATE RWTACHO_STRESS_UNSYNCED=${unsynced}
                                             RWTACHO_STRESS_INTERRUPTS=${interrupts}U)
  target_link_libraries(${name} PRIVATE rwtacho_core rwtacho_model ${board_libraries} rwtacho_cortex_m_runtime
                                        rwtacho_cortex_m_semihosting)
  target_link_options(${name} PRIVATE --specs=nano.specs --specs=nosys.specs ${RWTACHO_NO_HEAP_LINK})
  rwtacho_flight_target(${name})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
endfunction()
rwtacho_stress_image(preempt_stress 0 ${RWTACHO_STRESS_INTERRUPTS})
rwtacho_stress_image(preempt_stress_unsynced 1 200000 EXCLUDE_FROM_ALL)  # tears within a few thousand
