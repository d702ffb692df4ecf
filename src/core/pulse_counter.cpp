// Instantiations of the interrupt-side templates, so that the flight-rule checks (no float, no
// heap, no recursion, no runtime helper: tests/checks) see their object code on every target.
//
// The critical-section policy (the only one a Cortex-M0 has) is instantiated with a guard whose
// entry and exit are external functions defined nowhere: only the ISR_ functions are emitted
// here, so if any interrupt path took the guard this object would reference
// rwtacho_check_guard_enter/exit, and the cross check "the ISR object needs no runtime helper"
// (tests/checks/cross_build.sh) fails. The task-side reads are instantiated by the platform,
// with its real guard (platform/mps2: PRIMASK).
#include "rwtacho/core/pulse_counter.hpp"

extern "C" {
void rwtacho_check_guard_enter();
void rwtacho_check_guard_exit();
}

namespace rwtacho::core {

namespace checks {
/// A guard the linker could never satisfy: proof that no ISR_ function takes it.
struct UnlinkableGuard {
  class Guard {
   public:
    Guard() { rwtacho_check_guard_enter(); }
    ~Guard() { rwtacho_check_guard_exit(); }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
    Guard(Guard&&) = delete;
    Guard& operator=(Guard&&) = delete;
  };
};
using CheckedCsSync = CriticalSectionSync<UnlinkableGuard>;
}  // namespace checks

template void PulseCounter<checks::CheckedCsSync>::ISR_onEdge();
template void PulseCounter<checks::CheckedCsSync>::ISR_onEdgeCaptured(std::uint32_t);
template std::uint32_t PulseCounter<checks::CheckedCsSync>::ISR_total() const;
template void TickLatch<checks::CheckedCsSync>::ISR_onTick(std::uint32_t);

#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32
template class PulseCounter<AtomicSync>;
template class TickLatch<AtomicSync>;
#endif
}  // namespace rwtacho::core
