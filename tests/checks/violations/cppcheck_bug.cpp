// Violation found by static analysis: an out-of-bounds write the compiler does not reject.
#include <cstdint>

std::uint32_t lastSlot();
std::uint32_t lastSlot() {
  std::uint32_t slots[4] = {0U, 1U, 2U, 3U};
  slots[4] = 7U;
  return slots[3];
}
