// CppUTest runner for the flight-core suite. The memory-leak plugin is on: any new/delete that
// does not balance inside a test fails it.
#include <CppUTest/CommandLineTestRunner.h>

int main(int argc, char** argv) { return CommandLineTestRunner::RunAllTests(argc, argv); }
