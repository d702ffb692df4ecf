# aarch64 Linux OBC (e.g. a Cortex-A53 flight computer running Linux). Debian packages:
# g++-aarch64-linux-gnu, qemu-user (tests run under qemu-aarch64 through
# CMAKE_CROSSCOMPILING_EMULATOR). The whole tree builds, host tools included.
#
#   cmake -S . -B build/aarch64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake
#   cmake --build build/aarch64 && ctest --test-dir build/aarch64 -L core
#
# Status: written for the roadmap's cross targets (../shared/ROADMAP.md); not yet exercised
# in CI (the test suites' packages would need the arm64 multiarch variants).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
find_program(RWTACHO_QEMU_AARCH64 qemu-aarch64)
if(RWTACHO_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${RWTACHO_QEMU_AARCH64} -L /usr/aarch64-linux-gnu)
endif()
