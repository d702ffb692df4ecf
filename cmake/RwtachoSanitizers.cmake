# Sanitizer builds. RWTACHO_SANITIZE selects one profile for the whole build (every library,
# test and tool, flight code included, so a finding anywhere fails the test that reached it):
#
#   OFF                 no sanitizer (host-release, host-debug, stub, cross builds)
#   ON / address        AddressSanitizer + UndefinedBehaviorSanitizer (preset host-asan)
#   thread              ThreadSanitizer (preset host-tsan: the tests that run real threads)
#
# -fno-sanitize-recover=all turns every UBSan report into a failure (exit status != 0), so a
# finding fails its test instead of scrolling past in the log. The runtime options that make the
# rest of the reports fatal are set by the presets' test environment (CMakePresets.json).
# Any check that reads object code or owns malloc (symbol scan, call graph, allocation guard,
# callgrind) tests `if(RWTACHO_SANITIZE)` and stays out of these builds.
#
# RWTACHO_FUZZ (preset host-fuzz, clang only) instruments the libraries for libFuzzer coverage
# and builds tests/fuzz; it implies address.
set(RWTACHO_SANITIZE "OFF" CACHE STRING "Sanitizer profile: OFF, ON/address (ASan+UBSan), thread (TSan)")
set_property(CACHE RWTACHO_SANITIZE PROPERTY STRINGS OFF ON address thread)
option(RWTACHO_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies ASan+UBSan)" OFF)

string(TOLOWER "${RWTACHO_SANITIZE}" _rwtacho_san)
if(RWTACHO_FUZZ AND _rwtacho_san MATCHES "^(off|no|false|0|)$")
  set(_rwtacho_san address)
  set(RWTACHO_SANITIZE address)
endif()

if(_rwtacho_san MATCHES "^(on|yes|true|1|address)$")
  set(RWTACHO_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
elseif(_rwtacho_san STREQUAL "thread")
  # -Wno-tsan, the one suppression: GCC warns that TSan does not instrument the seqlock's
  # standalone fences (sync.hpp); every word they order is itself a std::atomic, so TSan still
  # sees no plain-memory access it could miss, and the protocol is proven by tests/sync_model.
  set(RWTACHO_SANITIZER_FLAGS -fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
elseif(_rwtacho_san MATCHES "^(off|no|false|0|)$")
  set(RWTACHO_SANITIZER_FLAGS "")
else()
  message(FATAL_ERROR "RWTACHO_SANITIZE='${RWTACHO_SANITIZE}': expected OFF, ON, address or thread")
endif()

if(RWTACHO_SANITIZER_FLAGS)
  add_compile_options(${RWTACHO_SANITIZER_FLAGS})
  add_link_options(${RWTACHO_SANITIZER_FLAGS})
  message(STATUS "rwtacho: sanitizers: ${RWTACHO_SANITIZER_FLAGS}")
  # the test presets write every report here (log_path), so one in a child process whose exit
  # status a test tolerates still fails scripts/ci/sanitize.sh
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/sanitizer-reports)
endif()

if(RWTACHO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RWTACHO_FUZZ needs clang (libFuzzer): configure with the host-fuzz preset")
  endif()
  # coverage instrumentation everywhere; only the fuzz executables link libFuzzer's main
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
