// Violation: a for-loop whose bound is a run-time value.
#include <cstdint>

std::uint32_t sumUpTo(const std::uint32_t* v, std::uint32_t n);
std::uint32_t sumUpTo(const std::uint32_t* v, std::uint32_t n) {
  std::uint32_t s = 0U;
  for (std::uint32_t i = 0U; i < n; ++i) {
    s += v[i];
  }
  return s;
}
