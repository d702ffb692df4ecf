# riscv64-linux-gnu Linux OBC (RV64GC). Debian: g++-riscv64-linux-gnu (the tests run under qemu-user,
# package qemu-user; cmake/RwtachoEmulator.cmake wires CMAKE_CROSSCOMPILING_EMULATOR).
# Compilers, sysroot and find-root modes only: what is built is chosen by the preset
# (CMakePresets.json: riscv64) or on the command line.
# What every Linux target shares: common/linux-gnu.cmake.
set(CMAKE_SYSTEM_PROCESSOR riscv64)
set(CMAKE_CXX_COMPILER riscv64-linux-gnu-g++)
include(${CMAKE_CURRENT_LIST_DIR}/common/linux-gnu.cmake)
