// CppUTest runner for the flight-core suite. The memory-leak plugin is on: any new/delete that
// does not balance inside a test fails it. The same runner runs on the host, under qemu-user and
// on bare-metal Cortex-M under qemu-system-arm (RWTACHO_TARGET_SEMIHOSTING: newlib's console
// through semihosting; argv and the exit status come and go through platform/runtime/cortex_m).
#include <CppUTest/CommandLineTestRunner.h>
#include <cstdio>

#if defined(RWTACHO_TARGET_SEMIHOSTING)
extern "C" void initialise_monitor_handles();  // newlib rdimon: opens stdin/stdout/stderr
#endif

int main(int argc, char** argv) {
#if defined(RWTACHO_TARGET_SEMIHOSTING)
  initialise_monitor_handles();
#endif
  const int failures = CommandLineTestRunner::RunAllTests(argc, argv);
  std::fflush(stdout);  // on bare metal nothing flushes after main
  return failures;
}
