// Violation: a stack frame beyond the budget of an entry point (16 KiB on the stack).
#include <cstdint>

std::uint32_t ISR_bigFrame(std::uint32_t i);
std::uint32_t ISR_bigFrame(std::uint32_t i) {
  volatile std::uint32_t scratch[4096] = {};
  scratch[i & 4095U] = i;
  return scratch[0];
}
