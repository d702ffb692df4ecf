# Bare-metal Cortex-M0 (ARMv6-M: no FPU, no LDREX/STREX, so no lock-free atomics: the core runs
# through CriticalSectionSync with the platform's PRIMASK guard; the flight core itself uses no
# floating point). Debian: gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib.
# Compilers, CPU flags and find-root modes only: the platform (platform/mps2) and what is built
# are chosen by the preset (CMakePresets.json: cortex-m0) or on the command line.
# What every bare-metal Arm target shares: common/arm-none-eabi.cmake.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(RWTACHO_CPU_FLAGS "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
include(${CMAKE_CURRENT_LIST_DIR}/common/arm-none-eabi.cmake)
