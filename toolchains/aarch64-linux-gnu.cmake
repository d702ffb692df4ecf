# aarch64-linux-gnu Linux OBC (Cortex-A53 class). Debian: g++-aarch64-linux-gnu (the tests run under qemu-user,
# package qemu-user; cmake/RwtachoEmulator.cmake wires CMAKE_CROSSCOMPILING_EMULATOR).
# Compilers, sysroot and find-root modes only: what is built is chosen by the preset
# (CMakePresets.json: arm64) or on the command line.
# What every Linux target shares: common/linux-gnu.cmake.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
include(${CMAKE_CURRENT_LIST_DIR}/common/linux-gnu.cmake)
