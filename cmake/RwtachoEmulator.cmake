# How a cross build runs its test programs: CMAKE_CROSSCOMPILING_EMULATOR, which ctest puts in
# front of every test command (CppUTest's own arm-embedded preset does the same).
#   Linux targets   qemu-user: qemu-<arch> -L <sysroot> (the toolchain file's CMAKE_FIND_ROOT_PATH)
#   bare metal      tests/core/run_qemu_system.sh qemu <machine> <options> --: qemu-system-arm with semihosting
#                   (RWTACHO_QEMU_MACHINE, set by the preset: mps2-an386, mps2-an385, microbit)
# When the emulator is not installed, the tests are still registered but run
# tests/core/emulator_missing.sh, which prints why and exits 77: ctest reports them as SKIPPED,
# loudly, never as passed.
if(NOT CMAKE_CROSSCOMPILING OR CMAKE_CROSSCOMPILING_EMULATOR)
  return()
endif()
set(RWTACHO_QEMU_MACHINE "" CACHE STRING "qemu-system-arm machine that runs bare-metal test images")
set(RWTACHO_QEMU_OPTIONS "" CACHE STRING "further qemu-system-arm options (one string, e.g. -global ...)")
set(_rwtacho_missing ${PROJECT_SOURCE_DIR}/tests/core/emulator_missing.sh)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(_qemu_arch ${CMAKE_SYSTEM_PROCESSOR})
  find_program(RWTACHO_QEMU_USER NAMES qemu-${_qemu_arch} qemu-${_qemu_arch}-static)
  list(GET CMAKE_FIND_ROOT_PATH 0 _sysroot)
  if(RWTACHO_QEMU_USER)
    set(CMAKE_CROSSCOMPILING_EMULATOR ${RWTACHO_QEMU_USER} -L ${_sysroot})
  else()
    set(CMAKE_CROSSCOMPILING_EMULATOR ${_rwtacho_missing} "qemu-${_qemu_arch} (Debian package qemu-user)")
  endif()
elseif(CMAKE_SYSTEM_NAME STREQUAL "Generic" AND CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  find_program(RWTACHO_QEMU_SYSTEM_ARM NAMES qemu-system-arm)
  if(NOT RWTACHO_QEMU_MACHINE)
    set(CMAKE_CROSSCOMPILING_EMULATOR ${_rwtacho_missing} "RWTACHO_QEMU_MACHINE (no QEMU machine named for this target)")
  elseif(RWTACHO_QEMU_SYSTEM_ARM)
    separate_arguments(_qemu_options UNIX_COMMAND "${RWTACHO_QEMU_OPTIONS}")
    set(CMAKE_CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/tests/core/run_qemu_system.sh
                                      ${RWTACHO_QEMU_SYSTEM_ARM} ${RWTACHO_QEMU_MACHINE} ${_qemu_options} --)
  else()
    set(CMAKE_CROSSCOMPILING_EMULATOR ${_rwtacho_missing} "qemu-system-arm (Debian package qemu-system-arm)")
  endif()
else()
  set(CMAKE_CROSSCOMPILING_EMULATOR ${_rwtacho_missing} "an emulator for ${CMAKE_SYSTEM_NAME}/${CMAKE_SYSTEM_PROCESSOR}")
endif()
message(STATUS "rwtacho: cross tests run through: ${CMAKE_CROSSCOMPILING_EMULATOR}")
