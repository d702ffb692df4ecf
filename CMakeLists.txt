# rwtacho: reaction-wheel tacho speed measurement, its error model and analysis loop.
#
# Targets (the units of the build):
#   rwtacho_hal       INTERFACE  hal/: contracts only
#   rwtacho_model     STATIC     the paper's equations and the exact forward model
#   rwtacho_core      STATIC     the flight core (ISR counter, sampling task, monitor)
#   rwtacho_platform  STATIC     backend chosen by RWTACHO_PLATFORM (platform/<name>)
#   rwtacho_effects   STATIC     physical effects, shared by simulator and analysis (host)
#   rwtacho_sim       STATIC     wheel simulator (host)
#   rwtacho_analysis  STATIC     analysis loop (host)
#   rwtacho           EXECUTABLE the one CLI: simulate, analyze, ... (host)
cmake_minimum_required(VERSION 3.22)
project(rwtacho VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RwtachoFlags)
include(RwtachoEmulator)
include(RwtachoPythonTests)

# Host tools (simulator, analysis, CLI, GoogleTest suites) need a hosted C++ library. A bare-metal
# cross build turns them off and builds only the target-portable part (hal, model, core, tests/core).
option(RWTACHO_BUILD_HOST_TOOLS "Build the simulator, analysis and the rwtacho CLI" ON)
option(RWTACHO_BUILD_TESTS "Build the test suites" ON)
option(RWTACHO_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)

# One variable selects the platform backend (OSAL-style BSP selection); an unknown value fails.
set(RWTACHO_PLATFORM "host" CACHE STRING "Platform backend: one folder under platform/")
set(RWTACHO_KNOWN_PLATFORMS host stub mps2_an386)
set_property(CACHE RWTACHO_PLATFORM PROPERTY STRINGS ${RWTACHO_KNOWN_PLATFORMS})
if(NOT RWTACHO_PLATFORM IN_LIST RWTACHO_KNOWN_PLATFORMS)
  message(FATAL_ERROR "RWTACHO_PLATFORM='${RWTACHO_PLATFORM}' is not a known platform. "
                      "Known: ${RWTACHO_KNOWN_PLATFORMS} (one folder each under platform/).")
endif()

add_subdirectory(hal)
add_subdirectory(src/model)
add_subdirectory(src/core)
add_subdirectory(platform)
# a board platform builds its firmware (platform/<board>, src/firmware/: the MPS2-AN386 demo); the
# Cortex-M0's emulated micro:bit runs the preemption stress firmware only (no board platform)
if(RWTACHO_PLATFORM STREQUAL "mps2_an386")
  add_subdirectory(src/firmware)
elseif(RWTACHO_BUILD_TESTS AND RWTACHO_QEMU_MACHINE STREQUAL "microbit")
  add_subdirectory(src/firmware/preempt_stress)
endif()

if(RWTACHO_BUILD_HOST_TOOLS)
  foreach(dir src/io src/can src/numeric src/effects src/sim src/analysis src/cli)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()

if(RWTACHO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
