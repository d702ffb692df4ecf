#include <cstdio>

#include "commands.hpp"

namespace rwtacho::cli {
int cmdAnalyze(int, char**) {
  std::fputs("rwtacho analyze: not built yet\n", stderr);
  return 1;
}
int cmdDemo(int, char**) {
  std::fputs("rwtacho demo: not built yet\n", stderr);
  return 1;
}
}  // namespace rwtacho::cli
