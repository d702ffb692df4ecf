# arm-linux-gnueabihf Linux OBC (Cortex-A7/A9 class, ARMv7-A hard float). Debian: g++-arm-linux-gnueabihf (the tests run under qemu-user,
# package qemu-user; cmake/RwtachoEmulator.cmake wires CMAKE_CROSSCOMPILING_EMULATOR).
# Compilers, sysroot and find-root modes only: what is built is chosen by the preset
# (CMakePresets.json: armhf) or on the command line.
# What every Linux target shares: common/linux-gnu.cmake.
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
include(${CMAKE_CURRENT_LIST_DIR}/common/linux-gnu.cmake)
