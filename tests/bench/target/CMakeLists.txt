# The sampling step's instruction count on the emulated Cortex-M, as a gate (docs/targets.md,
# "Instructions of one sampling step"): step_cost.cpp built at windows 1, 18 and kMaxWindow
# against this build's flight libraries (the preset's MinSizeRel), counted by single-stepping
# under qemu-system-arm and gdb (count_instructions.sh). Instruction counts under QEMU are
# deterministic, so this is a benchmark gate, not a timed test: the step must stay under its
# budget at every window and must not grow with the window (check_step_cost.sh).
#   Cortex-M4F, M3  1 000 instructions: issue 10's goal (the soft-float M3 must not be slower)
#   Cortex-M0       a no-regression ceiling (no goal in the issue): ARMv6-M has no hardware
#                   divide and no 32 x 32 -> 64 multiply; measured 3 488 at window 1, + ~5 %
string(FIND "${CMAKE_CXX_FLAGS}" "-mcpu=cortex-m0" _rwtacho_m0)
if(_rwtacho_m0 GREATER_EQUAL 0)
  set(RWTACHO_STEP_INSTRUCTION_BUDGET 3650)
else()
  set(RWTACHO_STEP_INSTRUCTION_BUDGET 1000)
endif()
# one image of step_cost.cpp at a window, with further compile definitions
function(rwtacho_step_cost_image name window)
  add_executable(${name} step_cost.cpp)
  target_compile_definitions(${name} PRIVATE STEP_COST_WINDOW=${window} RWTACHO_MODEL_INTEGER_ONLY=1 ${ARGN})
  target_compile_options(${name} PRIVATE ${RWTACHO_FLIGHT_LANGUAGE_FLAGS} ${RWTACHO_HOST_WARNINGS})
  target_link_libraries(${name} PRIVATE rwtacho_core rwtacho_model rwtacho_cortex_m_runtime rwtacho_cortex_m_semihosting)
  target_link_options(${name} PRIVATE --specs=nano.specs --specs=nosys.specs)
endfunction()
set(_images "")
foreach(window 1 18 128)
  rwtacho_step_cost_image(step_cost_w${window} ${window})
  list(APPEND _images $<TARGET_FILE:step_cost_w${window}>)
endforeach()
# the negative tests build the same images with a per-entry loop over the window in the step
set(_grows "")
foreach(window 1 128)
  rwtacho_step_cost_image(step_cost_grows_w${window} ${window} STEP_COST_INJECT_WINDOW_LOOP=1)
  list(APPEND _grows $<TARGET_FILE:step_cost_grows_w${window}>)
endforeach()
add_test(NAME bench_step_instructions
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_step_cost.sh ${RWTACHO_STEP_INSTRUCTION_BUDGET}
                 "${RWTACHO_QEMU_MACHINE}" "${RWTACHO_QEMU_OPTIONS}" ${_images})
set_tests_properties(bench_step_instructions PROPERTIES LABELS "bench;target" TIMEOUT 600 SKIP_RETURN_CODE 77)
# the gate bites: a budget below the step, and a step that grows with the window (the verdict
# must name the reason, so a gate that failed for another one does not pass these)
list(GET _images 0 _w1)
add_test(NAME bench_step_budget_bites COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_step_cost.sh 100
                                              "${RWTACHO_QEMU_MACHINE}" "${RWTACHO_QEMU_OPTIONS}" ${_w1})
add_test(NAME bench_step_growth_bites
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_step_cost.sh 100000 "${RWTACHO_QEMU_MACHINE}"
                 "${RWTACHO_QEMU_OPTIONS}" ${_grows})
set_tests_properties(bench_step_budget_bites PROPERTIES PASS_REGULAR_EXPRESSION "OVER BUDGET by")
set_tests_properties(bench_step_growth_bites PROPERTIES PASS_REGULAR_EXPRESSION "GROWS WITH THE WINDOW")
set_tests_properties(bench_step_budget_bites bench_step_growth_bites PROPERTIES LABELS "bench;target" TIMEOUT 600
                                                                                SKIP_RETURN_CODE 77)

# The capture step's instructions per edge (docs/targets.md, "The step with a capture
# estimator"): capture_cost.cpp at P 18 and 30, 60 and 3 000 rpm, window 18 (the pattern learned
# first: 3 x 128 samples and 12 revolutions, as count_step.sh --capture), counted from the marker
# (gdb-multiarch drives QEMU there). Budgets per edge of the sample, per target, ~5 % above what
# issue 11's second cost cut measured (docs/targets.md has the figures before and after):
#   Cortex-M4F  2 450 at 3 000 rpm, where the edges are the cost (measured 2 272-2 316; 3 374-3 418
#               before the cut, 5 232-5 302 before the first one); 4 700 at 60 rpm, where the
#               sample's fixed part (its two interval speeds) is spread over 1.8-3 edges (measured
#               4 265-4 466; 5 841-5 886 before). Every kind (1 calibrated, 2 T, 3 M/T) at P 30.
#   Cortex-M3   the M4F's budgets (the core has no float: the same code; measured 2 276-2 320 and
#               4 275-4 478). The calibrated images only, at P 18 and, at 60 rpm, P 30 (CI time).
#   Cortex-M0   a no-regression ceiling (no goal; no hardware divide, no 32 x 32 -> 64 multiply):
#               8 400 at 3 000 rpm (measured 7 916-7 977; 12 991-13 087 before), 16 550 at 60 rpm
#               (14 905-15 749; 22 220-22 520 before); the same images as the M3.
string(FIND "${CMAKE_CXX_FLAGS}" "-mcpu=cortex-m4" _rwtacho_m4)
string(FIND "${CMAKE_CXX_FLAGS}" "-mcpu=cortex-m3" _rwtacho_m3)
# KIND|P|MILLIRPM|BUDGET_PER_EDGE
if(_rwtacho_m4 GREATER_EQUAL 0)
  set(_capture_cases "1|18|60000|4700" "1|30|60000|4700" "1|18|3000000|2450" "1|30|3000000|2450" "2|30|3000000|2450"
                     "3|30|3000000|2450")
elseif(_rwtacho_m3 GREATER_EQUAL 0)
  set(_capture_cases "1|18|60000|4700" "1|30|60000|4700" "1|18|3000000|2450")
elseif(_rwtacho_m0 GREATER_EQUAL 0)
  set(_capture_cases "1|18|60000|16550" "1|30|60000|16550" "1|18|3000000|8400")
else()
  set(_capture_cases "")
endif()
if(_capture_cases)
  set(_capture_args "")
  foreach(case ${_capture_cases})
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 kind)
    list(GET case 1 pulses)
    list(GET case 2 millirpm)
    list(GET case 3 budget)
    math(EXPR samples "3 * 128 + 7200000 / ${millirpm} + 20")
    set(name capture_cost_k${kind}_p${pulses}_${millirpm})
    add_executable(${name} capture_cost.cpp)
    target_compile_definitions(
      ${name} PRIVATE CAPTURE_WINDOW=18 CAPTURE_KIND=${kind} CAPTURE_PULSES=${pulses} CAPTURE_MILLIRPM=${millirpm}
                      CAPTURE_SAMPLES=${samples} RWTACHO_MODEL_INTEGER_ONLY=1)
    target_compile_options(${name} PRIVATE ${RWTACHO_FLIGHT_LANGUAGE_FLAGS} ${RWTACHO_HOST_WARNINGS})
    target_link_libraries(${name} PRIVATE rwtacho_core rwtacho_model rwtacho_cortex_m_runtime
                                          rwtacho_cortex_m_semihosting)
    target_link_options(${name} PRIVATE --specs=nano.specs --specs=nosys.specs)
    list(APPEND _capture_args ${pulses} ${millirpm} ${budget} $<TARGET_FILE:${name}>)
  endforeach()
  add_test(NAME bench_capture_step_instructions
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_capture_cost.sh "${RWTACHO_QEMU_MACHINE}" "${RWTACHO_QEMU_OPTIONS}"
                   ${_capture_args})
  # the gate bites: a budget below the cheapest image's cost per edge must fail, naming the reason
  add_test(NAME bench_capture_budget_bites
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_capture_cost.sh "${RWTACHO_QEMU_MACHINE}" "${RWTACHO_QEMU_OPTIONS}"
                   18 60000 100 $<TARGET_FILE:capture_cost_k1_p18_60000>)
  set_tests_properties(bench_capture_budget_bites PROPERTIES PASS_REGULAR_EXPRESSION "OVER BUDGET by")
  set_tests_properties(bench_capture_step_instructions bench_capture_budget_bites
                       PROPERTIES LABELS "bench;target" TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
