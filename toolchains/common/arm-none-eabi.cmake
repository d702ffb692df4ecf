# What the bare-metal Arm toolchain files (../arm-none-eabi-cortex-*.cmake) share; each sets its
# system name, compiler and RWTACHO_CPU_FLAGS (the lines scripts read from it), then includes this.
# Debian: gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib.
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no board to link a test program for
set(CMAKE_C_FLAGS_INIT "${RWTACHO_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${RWTACHO_CPU_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${RWTACHO_CPU_FLAGS}")
include(${CMAKE_CURRENT_LIST_DIR}/find-root-modes.cmake)
