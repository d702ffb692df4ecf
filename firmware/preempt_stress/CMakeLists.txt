# The preemption stress firmware on the MPS2-AN386 (issue 12, docs/reliability.md): the core's ISR
# entries called from a fast timer interrupt while the task reads and steps (main.cpp). Flight
# flags, allocators wrapped. preempt_stress_unsynced (not built by default): the same with a
# snapshot published without any protocol, which the stress must catch (tests/firmware).
include(${PROJECT_SOURCE_DIR}/firmware/no_heap_link.cmake)
set(RWTACHO_STRESS_INTERRUPTS 1000000 CACHE STRING "Stress interrupts per run of preempt_stress")

function(rwtacho_stress_image name unsynced interrupts)
  add_executable(${name} ${ARGN} main.cpp channel.cpp stress_isr.cpp ${PROJECT_SOURCE_DIR}/firmware/tacho_demo/text_line.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/firmware/tacho_demo
                                             ${PROJECT_SOURCE_DIR}/tests/firmware/violations)
  target_compile_definitions(${name} PRIVATE RWTACHO_STRESS_UNSYNCED=${unsynced}
                                             RWTACHO_STRESS_INTERRUPTS=${interrupts}U)
  target_link_libraries(${name} PRIVATE rwtacho_core rwtacho_model rwtacho_platform rwtacho_cortex_m_runtime
                                        rwtacho_cortex_m_semihosting)
  target_link_options(${name} PRIVATE --specs=nano.specs --specs=nosys.specs ${RWTACHO_NO_HEAP_LINK})
  rwtacho_flight_target(${name})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
endfunction()
rwtacho_stress_image(preempt_stress 0 ${RWTACHO_STRESS_INTERRUPTS})
rwtacho_stress_image(preempt_stress_unsynced 1 200000 EXCLUDE_FROM_ALL)  # tears within a few thousand
