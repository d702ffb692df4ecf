// FUZZ_CHECK: a property a fuzz target asserts. On failure it prints what broke and aborts, so
// libFuzzer saves the input as a crash artifact (tests/fuzz/README.md: it becomes a corpus entry).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#define FUZZ_CHECK(cond, what)                                                                                 \
  do {                                                                                                         \
    if (!(cond)) {                                                                                             \
      std::fprintf(stderr, "FUZZ_CHECK failed at %s:%d: %s\n", __FILE__, __LINE__, std::string(what).c_str()); \
      std::abort();                                                                                            \
    }                                                                                                          \
  } while (0)
