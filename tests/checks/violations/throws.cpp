// Violation: exceptions in flight code (faults are data, not throws).
#include <cstdint>

std::uint32_t checkedDivide(std::uint32_t a, std::uint32_t b);
std::uint32_t checkedDivide(std::uint32_t a, std::uint32_t b) {
  if (b == 0U) {
    throw b;
  }
  return a / b;
}
