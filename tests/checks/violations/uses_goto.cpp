// Violation: goto.
#include <cstdint>

std::uint32_t firstSetBit(std::uint32_t x);
std::uint32_t firstSetBit(std::uint32_t x) {
  std::uint32_t i = 0U;
  for (; i < 32U; ++i) {
    if (((x >> i) & 1U) != 0U) {
      goto found;
    }
  }
  return 32U;
found:
  return i;
}
