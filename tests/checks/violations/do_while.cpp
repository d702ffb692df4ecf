// Violation: a do-while loop.
#include <cstdint>

std::uint32_t digits(std::uint32_t x);
std::uint32_t digits(std::uint32_t x) {
  std::uint32_t n = 0U;
  do {
    ++n;
    x /= 10U;
  } while (x != 0U);
  return n;
}
