# The firmware images under QEMU (src/firmware/), label "firmware": the demo on the MPS2-AN386
#   firmware_telemetry_<config>     run it under QEMU (hard timeout) and check its telemetry
#                                   against the model (check_telemetry.py)
#   firmware_telemetry_detects_wrong_wheel   the checker fails when the firmware's counts are not
#                                   those of the wheel it is told about (it compares, not trusts)
#   firmware_symbols                no heap, float helpers, exceptions, RTTI, atexit/__dso_handle,
#                                   OS in the linked images (check_symbols.py --image)
#   firmware_violation_<rule>       an image with that violation linked in is caught
#   firmware_stack_<image>          worst-case stack of each interrupt handler, the step and main
#   firmware_stack_budget_bites     the same graphs against a budget below the measured figure fail
#   firmware_preempt_stress         issue 12: the ISR entries from a fast interrupt while the task
#                                   reads and steps; nothing torn, lost or duplicated (check_stress.py)
#   firmware_preempt_stress_catches_unsynced   the same with an unprotected snapshot: caught
#   firmware_symbols_preempt_stress the flight-rule symbol check on the stress image
# (the preemption stress runs on the micro:bit in the cortex-m0 preset too: stress_tests.cmake)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(checks ${PROJECT_SOURCE_DIR}/tests/checks)
set(fw ${CMAKE_CURRENT_SOURCE_DIR})
find_program(RWTACHO_QEMU_SYSTEM_ARM NAMES qemu-system-arm)
if(NOT RWTACHO_QEMU_SYSTEM_ARM)
  set(RWTACHO_QEMU_SYSTEM_ARM qemu-system-arm)  # the check scripts report the SKIP (exit 77)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/stress_tests.cmake)  # every board that builds preempt_stress
# the tests that run `cmake --build` in this tree: one ninja at a time in it (scripts/ci/cross.sh: ctest -j)
set_tests_properties(firmware_preempt_stress_catches_unsynced PROPERTIES RESOURCE_LOCK rwtacho_build_tree)
if(NOT TARGET tacho_demo)
  get_property(fw_tests DIRECTORY PROPERTY TESTS)
  set_tests_properties(${fw_tests} PROPERTIES LABELS "firmware;target" SKIP_RETURN_CODE 77)
  set_tests_properties(firmware_preempt_stress PROPERTIES TIMEOUT 900)
  return()
endif()
include(${PROJECT_SOURCE_DIR}/src/firmware/tacho_demo/demo_wheel.cmake)
include(${PROJECT_SOURCE_DIR}/src/firmware/no_heap_link.cmake)
set(wheel --rpm-milli ${RWTACHO_DEMO_RPM_MILLI} --pulses ${RWTACHO_DEMO_PULSES}
          --start-mdeg ${RWTACHO_DEMO_START_MDEG} --seconds ${RWTACHO_DEMO_SECONDS} --clock-hz ${RWTACHO_DEMO_CLOCK_HZ})

foreach(config IN ITEMS nonuniform ideal)
  set(image tacho_demo)
  if(config STREQUAL "ideal")
    set(image tacho_demo_ideal)
  endif()
  add_test(NAME firmware_telemetry_${config}
           COMMAND ${Python3_EXECUTABLE} ${fw}/check_telemetry.py --qemu ${RWTACHO_QEMU_SYSTEM_ARM}
                   --elf $<TARGET_FILE:${image}> --expect ${config} --log ${CMAKE_CURRENT_BINARY_DIR}/${image}.telemetry
                   --timeout 120 ${wheel} --offsets-mdeg=${RWTACHO_DEMO_OFFSETS_MDEG})
endforeach()
# the same run checked against a wheel whose pulses are misplaced the other way: must fail
string(REPLACE "," ";" offsets "${RWTACHO_DEMO_OFFSETS_MDEG}")
set(flipped_list "")
foreach(offset IN LISTS offsets)
  math(EXPR negated "0 - (${offset})")
  list(APPEND flipped_list ${negated})
endforeach()
string(JOIN "," flipped ${flipped_list})
add_test(NAME firmware_telemetry_detects_wrong_wheel
         COMMAND ${Python3_EXECUTABLE} ${fw}/check_telemetry.py --qemu ${RWTACHO_QEMU_SYSTEM_ARM}
                 --elf $<TARGET_FILE:tacho_demo> --expect nonuniform
                 --log ${CMAKE_CURRENT_BINARY_DIR}/wrong_wheel.telemetry --timeout 120 ${wheel} --offsets-mdeg=${flipped})
set_tests_properties(firmware_telemetry_detects_wrong_wheel PROPERTIES
                     PASS_REGULAR_EXPRESSION "FAIL: sample [0-9]+: count [0-9]+, the wheel crossed")

add_test(NAME firmware_symbols COMMAND ${Python3_EXECUTABLE} ${checks}/check_symbols.py --image --nm ${CMAKE_NM}
                                       $<TARGET_FILE:tacho_demo> $<TARGET_FILE:tacho_demo_ideal>)

# Images with one violation each (not built by default: the tests build them)
function(violation_image name source root)
  add_executable(${name} EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/src/firmware/tacho_demo/main.cpp ${source})
  target_compile_definitions(${name} PRIVATE RWTACHO_DEMO_IDEAL=0 RWTACHO_DEMO_SAMPLES=1U
                                             RWTACHO_DEMO_THETA_E_MDEG=${RWTACHO_DEMO_THETA_E_MDEG}U)
  target_link_libraries(${name} PRIVATE rwtacho_demo_common rwtacho_core rwtacho_model rwtacho_platform
                                        rwtacho_cortex_m_runtime rwtacho_cortex_m_semihosting)
  # -u: the violation is a root of the runtime's --gc-sections (nothing in main calls it)
  target_link_options(${name} PRIVATE --specs=nano.specs --specs=nosys.specs -Wl,-u,${root} ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
endfunction()
violation_image(fw_violation_heap ${checks}/violations/calls_new.cpp _Z11makeCounterv)
violation_image(fw_violation_heap_wrapped ${checks}/violations/calls_new.cpp _Z11makeCounterv ${RWTACHO_NO_HEAP_LINK})
violation_image(fw_violation_double ${fw}/violations/uses_double.cpp _Z18scaleByOneAndAHalfi)
violation_image(fw_violation_throws ${fw}/violations/throws.cpp _Z10failLoudlyi)
set_source_files_properties(${fw}/violations/throws.cpp PROPERTIES COMPILE_OPTIONS "-fexceptions;-frtti")
violation_image(fw_violation_static_dtor ${fw}/violations/static_dtor.cpp _Z9countLinev)

set(expect ${fw}/expect_image_violation.sh)
set(sym ${Python3_EXECUTABLE} ${checks}/check_symbols.py ${CMAKE_NM})
function(violation_test rule regex)
  add_test(NAME firmware_violation_${rule}
           COMMAND bash ${expect} symbols ${PROJECT_BINARY_DIR} fw_violation_${rule}
                   ${CMAKE_CURRENT_BINARY_DIR}/fw_violation_${rule}.elf ${sym} "${regex}")
endfunction()
violation_test(heap "heap: defines (malloc|operator new)")
violation_test(double "float: defines __aeabi_d")
violation_test(throws "exceptions: defines __cxa_throw")
violation_test(static_dtor "os-libc: defines (__cxa_atexit|__dso_handle)")
add_test(NAME firmware_violation_heap_wrapped
         COMMAND bash ${expect} link ${PROJECT_BINARY_DIR} fw_violation_heap_wrapped "undefined reference to .__wrap_")
set_tests_properties(firmware_violation_heap firmware_violation_double firmware_violation_throws
                     firmware_violation_static_dtor firmware_violation_heap_wrapped PROPERTIES RESOURCE_LOCK rwtacho_build_tree)

# Stack budgets (docs/targets.md): an interrupt handler's own frames (the hardware's exception
# frame, 32 B or 104 B with the FPU context, comes on top: docs), the step, and main (everything
# the task does, the step included; the image reserves 8 KiB of stack: platform/runtime/cortex_m)
set(libgcc --allow-external=__aeabi_uldivmod --allow-external=__aeabi_ldivmod --allow-external=__aeabi_lmul)
set(budgets --entry "void Irq8_Handler[(]=64" --entry "void Irq9_Handler[(]=64" --entry "void Irq10_Handler[(]=64"
            --entry "SpeedTask<.*>::step=512" --entry "^int main[(]=1536")
foreach(image IN ITEMS tacho_demo tacho_demo_ideal)
  add_test(NAME firmware_stack_${image}
           COMMAND bash ${fw}/check_stack.sh ${PROJECT_BINARY_DIR} ${image} ${Python3_EXECUTABLE}
                   ${checks}/check_callgraph.py ${budgets} ${libgcc})
endforeach()
add_test(NAME firmware_stack_budget_bites
         COMMAND bash ${fw}/check_stack.sh ${PROJECT_BINARY_DIR} tacho_demo ${Python3_EXECUTABLE}
                 ${checks}/check_callgraph.py --entry "void Irq9_Handler[(]=4" ${libgcc})
set_tests_properties(firmware_stack_budget_bites PROPERTIES
                     PASS_REGULAR_EXPRESSION "FLIGHT RULE VIOLATED: stack of void Irq9_Handler[(][)] is [0-9]+ B, budget 4 B")

get_property(fw_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${fw_tests} PROPERTIES LABELS "firmware;target" TIMEOUT 180 SKIP_RETURN_CODE 77)
set_tests_properties(firmware_preempt_stress PROPERTIES TIMEOUT 900)
