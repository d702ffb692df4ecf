# Flight-core suite (CppUTest): the suite that also runs on emulated targets. CppUTest comes from
# Debian's package; its CMake config is broken (points at /usr/lib/include), pkg-config works.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)

add_executable(core_tests
  main.cpp
  test_fixed_point.cpp
)
target_link_libraries(core_tests PRIVATE rwtacho_core rwtacho_model PkgConfig::CPPUTEST)
target_include_directories(core_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME core_tests COMMAND core_tests -v)
