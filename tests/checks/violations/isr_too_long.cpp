// Violation (cross check "ISR entries within 20 instructions", issue 10's cycle goal): one
// interrupt entry of 12 register writes of 12 constants (about 25 instructions), and one with a
// data-dependent branch (its static count would no longer be what it executes). Built for a
// bare-metal target, check_isr_length.py must report both (tests/checks/cross_build.sh).
#include <cstdint>

namespace violation {
struct SlowIsr {
  static void ISR_tooLong(volatile std::uint32_t* regs);
  static void ISR_branches(volatile std::uint32_t* regs, std::uint32_t v);
};

void SlowIsr::ISR_tooLong(volatile std::uint32_t* regs) {
  regs[0] = 11U;
  regs[1] = 22U;
  regs[2] = 33U;
  regs[3] = 44U;
  regs[4] = 55U;
  regs[5] = 66U;
  regs[6] = 77U;
  regs[7] = 88U;
  regs[8] = 99U;
  regs[9] = 111U;
  regs[10] = 122U;
  regs[11] = 133U;
}

void SlowIsr::ISR_branches(volatile std::uint32_t* regs, std::uint32_t v) {
  if (v > 3U) {
    regs[0] = v;
  }
}
}  // namespace violation
