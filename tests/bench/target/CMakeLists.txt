# The sampling step's instruction count on the emulated Cortex-M, as a gate (docs/targets.md,
# "Instructions of one sampling step"): step_cost.cpp built at windows 1, 18 and kMaxWindow
# against this build's flight libraries (the preset's MinSizeRel), counted by single-stepping
# under qemu-system-arm and gdb (count_instructions.sh). Instruction counts under QEMU are
# deterministic, so this is a benchmark gate, not a timed test: the step must stay under its
# budget at every window and flat in the window.
#   Cortex-M4F, M3  1 000 instructions: issue 10's goal (the soft-float M3 must not be slower)
#   Cortex-M0       a no-regression ceiling (no goal in the issue): ARMv6-M has no hardware
#                   divide and no 32 x 32 -> 64 multiply, its figure is the measured one + ~5 %
string(FIND "${CMAKE_CXX_FLAGS}" "-mcpu=cortex-m0" _rwtacho_m0)
if(_rwtacho_m0 GREATER_EQUAL 0)
  set(RWTACHO_STEP_INSTRUCTION_BUDGET 3000 CACHE STRING "most instructions one SpeedTask::step may execute")
else()
  set(RWTACHO_STEP_INSTRUCTION_BUDGET 1000 CACHE STRING "most instructions one SpeedTask::step may execute")
endif()
set(_images "")
foreach(window 1 18 128)
  add_executable(step_cost_w${window} step_cost.cpp)
  target_compile_definitions(step_cost_w${window} PRIVATE STEP_COST_WINDOW=${window} RWTACHO_MODEL_INTEGER_ONLY=1)
  target_compile_options(step_cost_w${window} PRIVATE ${RWTACHO_FLIGHT_LANGUAGE_FLAGS} ${RWTACHO_HOST_WARNINGS})
  target_link_libraries(step_cost_w${window} PRIVATE rwtacho_core rwtacho_model rwtacho_cortex_m_runtime
                                                     rwtacho_cortex_m_semihosting)
  target_link_options(step_cost_w${window} PRIVATE --specs=nano.specs --specs=nosys.specs)
  list(APPEND _images $<TARGET_FILE:step_cost_w${window}>)
endforeach()
add_test(NAME bench_step_instructions
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_step_cost.sh ${RWTACHO_STEP_INSTRUCTION_BUDGET}
                 "${RWTACHO_QEMU_MACHINE}" "${RWTACHO_QEMU_OPTIONS}" ${_images})
set_tests_properties(bench_step_instructions PROPERTIES LABELS "bench;target" TIMEOUT 600 SKIP_RETURN_CODE 77)
