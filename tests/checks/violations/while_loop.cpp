// Violation: a while loop (its bound depends on the data).
#include <cstdint>

std::uint32_t popCount(std::uint32_t x);
std::uint32_t popCount(std::uint32_t x) {
  std::uint32_t n = 0U;
  while (x != 0U) {
    n += x & 1U;
    x >>= 1U;
  }
  return n;
}
