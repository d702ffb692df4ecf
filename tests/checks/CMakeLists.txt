# Mechanical flight-rule checks (ctest, label "checks"). Each rule has a checker and, under
# violations/, a deliberately bad source that the checker must reject (run_violation.py).
#
#   checks_symbols_core        (a) nm scan of librwtacho_core.a: no heap, exceptions, RTTI,
#                                  float helpers, libm, OS/libc
#   checks_symbols_hal         (a) the same on one static backend per hal/ contract
#   checks_callgraph_core      (b) -fcallgraph-info: no recursion, no indirect calls, stack budget
#   checks_loops_flight        (c) fixed-bound loops: no while/do/goto, constant for-bounds
#   checks_includes_flight     (d) no OS/POSIX header in the flight core
#   checks_clang_tidy_flight   (e) clang-tidy, strict flight profile (src/core/.clang-tidy)
#   checks_cppcheck_flight     (e) cppcheck over the flight dirs
#   checks_clang_format            every C++ file formatted with the repo's .clang-format
#   checks_violation_<case>        each bad source is caught (the control `good` passes all)
#   checks_cross_core_<target> (f) core, HAL contracts and the flight platform cross-compile for
#                                  each target in toolchains/ (-Werror) and their object code
#                                  passes (a) with the target's nm; the ISR object is self-contained;
#                                  bare metal: each ISR entry straight-line, <= 20 instructions
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(RWTACHO_NM NAMES ${CMAKE_NM} nm)
find_program(RWTACHO_CLANG_TIDY NAMES clang-tidy clang-tidy-16 clang-tidy-15 clang-tidy-14)
find_program(RWTACHO_CPPCHECK NAMES cppcheck)
find_program(RWTACHO_CROSS_CLANG NAMES clang++ clang++-16 clang++-15 clang++-14)
set(checks ${CMAKE_CURRENT_SOURCE_DIR})

# (a) and (b) read the object code: a sanitizer build instruments it (__asan_* calls), so they
# run only in uninstrumented builds (host-release, host-debug, stub: every CI run has one).
if(RWTACHO_SANITIZE)
  message(STATUS "rwtacho checks: sanitizers on: object-code checks (symbols, call graph) not added")
else()
  # (a) symbols
  add_test(NAME checks_symbols_core
           COMMAND Python3::Interpreter ${checks}/check_symbols.py --nm ${RWTACHO_NM} $<TARGET_FILE:rwtacho_core>)
  # the HAL's contracts: one statically allocated backend each (tests/checks/hal_contracts.cpp)
  add_test(NAME checks_symbols_hal
           COMMAND Python3::Interpreter ${checks}/check_symbols.py --nm ${RWTACHO_NM}
                   $<TARGET_OBJECTS:rwtacho_hal_contracts>
           COMMAND_EXPAND_LISTS)

  # (b) call graph and stack. Budgets: 256 B for an ISR, 1 KiB for the task (they hold at -O0 too;
  #     measured figures in docs/flight-core.md).
  if(RWTACHO_FLIGHT_ANALYSIS_FLAGS)
    add_test(NAME checks_callgraph_core
             COMMAND Python3::Interpreter ${checks}/check_callgraph.py
                     --entry "ISR_onEdge=256" --entry "ISR_onTick=256"
                     --entry "SpeedTask<.*>::step=1024" --entry "SpeedTask<.*>::configure=1024"
                     --entry "SpeedTask<.*>::sampleWithCapture=2048"
                     $<TARGET_OBJECTS:rwtacho_core>
             COMMAND_EXPAND_LISTS)
  else()
    message(STATUS "rwtacho checks: compiler has no -fcallgraph-info; checks_callgraph_core not added")
  endif()
endif()

# (c) loops, (d) includes
add_test(NAME checks_loops_flight COMMAND Python3::Interpreter ${checks}/check_loops.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME checks_includes_flight
         COMMAND Python3::Interpreter ${checks}/check_includes.py --root ${PROJECT_SOURCE_DIR})

# (e) clang-tidy and cppcheck (SKIP, with a message, when not installed)
add_test(NAME checks_clang_tidy_flight
         COMMAND Python3::Interpreter ${checks}/run_clang_tidy.py --root ${PROJECT_SOURCE_DIR}
                 --build ${PROJECT_BINARY_DIR} --clang-tidy "${RWTACHO_CLANG_TIDY}")
add_test(NAME checks_cppcheck_flight
         COMMAND Python3::Interpreter ${checks}/run_cppcheck.py --root ${PROJECT_SOURCE_DIR}
                 --cppcheck "${RWTACHO_CPPCHECK}")
set_tests_properties(checks_clang_tidy_flight checks_cppcheck_flight PROPERTIES SKIP_RETURN_CODE 77)

# house style: every C++ file of the repository formatted with the repo's .clang-format, none exempt
find_program(RWTACHO_CLANG_FORMAT NAMES clang-format clang-format-14 clang-format-15 clang-format-16)
add_test(NAME checks_clang_format
         COMMAND Python3::Interpreter ${checks}/check_format.py --root ${PROJECT_SOURCE_DIR}
                 --clang-format "${RWTACHO_CLANG_FORMAT}")
add_test(NAME checks_clang_format_rejects
         COMMAND Python3::Interpreter ${checks}/check_format_rejects.py --root ${PROJECT_SOURCE_DIR}
                 --clang-format "${RWTACHO_CLANG_FORMAT}")
set_tests_properties(checks_clang_format checks_clang_format_rejects PROPERTIES SKIP_RETURN_CODE 77)

# Negative tests: every rule fails when violated. The bad sources are compiled with the flight
# options exactly as rwtacho_flight_target applies them (RwtachoFlags.cmake), in the build type's
# optimisation (the call graph depends on it).
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
separate_arguments(config_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}}")
string(JOIN " " violation_flags ${config_flags} ${RWTACHO_FLIGHT_COMPILE_OPTIONS})
set(violation_cases good uses_float uses_libm calls_new throws uses_rtti recursion big_stack while_loop
                    do_while uses_goto runtime_loop_bound os_header cppcheck_bug)
foreach(case IN LISTS violation_cases)
  add_test(NAME checks_violation_${case}
           COMMAND Python3::Interpreter ${checks}/run_violation.py --case ${case} --root ${PROJECT_SOURCE_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/violations --cxx ${CMAKE_CXX_COMPILER}
                   "--flags=${violation_flags}" --nm ${RWTACHO_NM}
                   --clang-tidy "${RWTACHO_CLANG_TIDY}" --cppcheck "${RWTACHO_CPPCHECK}"
                   --cross-cxx "${RWTACHO_CROSS_CLANG}")
  set_tests_properties(checks_violation_${case} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# (f) cross builds of the core for bare-metal targets (toolchains/), checked with the target's nm
foreach(target IN ITEMS arm-none-eabi-cortex-m4f arm-none-eabi-cortex-m3 arm-none-eabi-cortex-m0
                       arm-linux-gnueabihf aarch64-linux-gnu riscv64-linux-gnu)
  add_test(NAME checks_cross_core_${target}
           COMMAND bash ${checks}/cross_build.sh ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/toolchains/${target}.cmake
                   ${CMAKE_CURRENT_BINARY_DIR}/cross-${target} ${checks} ${Python3_EXECUTABLE})
  set_tests_properties(checks_cross_core_${target} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

get_property(check_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${check_tests} PROPERTIES LABELS "checks" TIMEOUT 120)
# clang-tidy with the analyzer over every flight translation unit (ten since the capture-timer
# estimators) needs more than the others on a loaded 2-core machine
set_tests_properties(checks_clang_tidy_flight PROPERTIES TIMEOUT 300)
# one clang-format process per 64 files (3 s on an idle machine, 97 s measured at load 18)
set_tests_properties(checks_clang_format PROPERTIES TIMEOUT 300)
# a cross check configures and builds the flight libraries for its target: more than a scan
foreach(target IN ITEMS arm-none-eabi-cortex-m4f arm-none-eabi-cortex-m3 arm-none-eabi-cortex-m0
                       arm-linux-gnueabihf aarch64-linux-gnu riscv64-linux-gnu)
  set_tests_properties(checks_cross_core_${target} PROPERTIES TIMEOUT 600)
  set_tests_properties(checks_cross_core_${target} PROPERTIES COST 15)  # 10-16 s each: started early (docs/ci.md)
endforeach()
set_tests_properties(checks_clang_tidy_flight PROPERTIES COST 18)  # 18 s: started early (docs/ci.md)
