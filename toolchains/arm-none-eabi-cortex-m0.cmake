# Bare-metal Cortex-M0 (no FPU, no 32-bit atomic add: the core's ISR/task handoff must use a
# critical-section policy there, see ../shared/ROADMAP.md). Debian package: gcc-arm-none-eabi (+ libnewlib-arm-none-eabi).
# Builds the target-portable part only: hal, model and core (tests are off: the core's CppUTest
# suite on the target needs a cross-compiled CppUTest, the roadmap item).
#
#   cmake -S . -B build/m0 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-none-eabi-cortex-m0.cmake
#   cmake --build build/m0
#
# Status: CI builds the core with this file and checks its object code with the target's nm
# (ctest -R checks_cross_core, tests/checks/cross_build.sh). Running the core's CppUTest suite
# on the target (qemu-system-arm -M mps2-an386, semihosting) is the roadmap's next step.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(RWTACHO_CPU_FLAGS "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
set(CMAKE_C_FLAGS_INIT "${RWTACHO_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${RWTACHO_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=rdimon.specs")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(RWTACHO_PLATFORM stub CACHE STRING "" FORCE)
set(RWTACHO_BUILD_HOST_TOOLS OFF CACHE BOOL "" FORCE)
set(RWTACHO_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
set(RWTACHO_BUILD_TESTS OFF CACHE BOOL "" FORCE)
