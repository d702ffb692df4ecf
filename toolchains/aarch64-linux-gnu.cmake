# aarch64-linux-gnu Linux OBC (Cortex-A53 class). Debian: g++-aarch64-linux-gnu (the tests run under qemu-user,
# package qemu-user; cmake/RwtachoEmulator.cmake wires CMAKE_CROSSCOMPILING_EMULATOR).
# Compilers, sysroot and find-root modes only: what is built is chosen by the preset
# (CMakePresets.json: arm64) or on the command line.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
