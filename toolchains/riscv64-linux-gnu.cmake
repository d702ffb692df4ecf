# riscv64-linux-gnu Linux OBC (RV64GC). Debian: g++-riscv64-linux-gnu (the tests run under qemu-user,
# package qemu-user; cmake/RwtachoEmulator.cmake wires CMAKE_CROSSCOMPILING_EMULATOR).
# Compilers, sysroot and find-root modes only: what is built is chosen by the preset
# (CMakePresets.json: riscv64) or on the command line.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR riscv64)
set(CMAKE_C_COMPILER riscv64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER riscv64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/riscv64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
