# What the Linux OBC toolchain files (../<triple>.cmake) share; each sets its processor and its C++
# compiler <triple>-g++ (the line scripts read from it), then includes this. Debian:
# g++-<triple> (the tests run under qemu-user; cmake/RwtachoEmulator.cmake wires
# CMAKE_CROSSCOMPILING_EMULATOR).
set(CMAKE_SYSTEM_NAME Linux)
string(REGEX REPLACE "-g\\+\\+$" "" _rwtacho_triple "${CMAKE_CXX_COMPILER}")
set(CMAKE_C_COMPILER ${_rwtacho_triple}-gcc)
set(CMAKE_FIND_ROOT_PATH /usr/${_rwtacho_triple})
include(${CMAKE_CURRENT_LIST_DIR}/find-root-modes.cmake)
