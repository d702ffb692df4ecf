# Bare-metal Cortex-M4F (hard-float ABI with the FPv4-SP FPU; the flight core itself uses no
# floating point). Debian: gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib.
# Compilers, CPU flags and find-root modes only: the platform (platform/mps2) and what is built
# are chosen by the preset (CMakePresets.json: cortex-m4f) or on the command line.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(RWTACHO_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CMAKE_C_FLAGS_INIT "${RWTACHO_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${RWTACHO_CPU_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${RWTACHO_CPU_FLAGS}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
