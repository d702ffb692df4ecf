# Real interrupt preemption (issue 12, firmware/preempt_stress, docs/reliability.md), on whichever
# board this build runs it: the MPS2-AN386 (cortex-m4f preset) or the micro:bit (cortex-m0)
if(RWTACHO_QEMU_MACHINE STREQUAL "microbit")
  # the Cortex-M0 board: its console is semihosting; the preset enlarges the nRF51's memories
  set(stress_board --machine microbit --console semihosting)
  separate_arguments(qemu_options UNIX_COMMAND "${RWTACHO_QEMU_OPTIONS}")
  foreach(option IN LISTS qemu_options)
    list(APPEND stress_board "--qemu-option=${option}")
  endforeach()
else()
  set(stress_board --machine mps2-an386 --console uart)
endif()
string(JOIN " " stress_board_text ${stress_board})
add_test(NAME firmware_preempt_stress
         COMMAND ${Python3_EXECUTABLE} ${fw}/check_stress.py --qemu ${RWTACHO_QEMU_SYSTEM_ARM} ${stress_board}
                 --elf $<TARGET_FILE:preempt_stress> --log ${CMAKE_CURRENT_BINARY_DIR}/preempt_stress.out
                 --min-interrupts ${RWTACHO_STRESS_INTERRUPTS} --timeout 600)
# the same stress with the snapshot unprotected: it must find the tearing (built by the test)
add_test(NAME firmware_preempt_stress_catches_unsynced
         COMMAND bash -c "cmake --build '${PROJECT_BINARY_DIR}' --target preempt_stress_unsynced > '${CMAKE_CURRENT_BINARY_DIR}/unsynced.build.log' 2>&1 || { cat '${CMAKE_CURRENT_BINARY_DIR}/unsynced.build.log'; exit 1; }; exec '${Python3_EXECUTABLE}' '${fw}/check_stress.py' --qemu '${RWTACHO_QEMU_SYSTEM_ARM}' --elf '${PROJECT_BINARY_DIR}/src/firmware/preempt_stress/preempt_stress_unsynced.elf' --log '${CMAKE_CURRENT_BINARY_DIR}/preempt_stress_unsynced.out' --expect torn ${stress_board_text}")

# the stress image obeys the flight rules like the firmware (no heap, float helpers, exceptions,
# RTTI, atexit, OS in the linked image)
add_test(NAME firmware_symbols_preempt_stress
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/checks/check_symbols.py --image --nm ${CMAKE_NM}
                 $<TARGET_FILE:preempt_stress>)
