// Violation (cross check "ISR object self-contained"): a tick ISR that reads the edge counter
// with the task-side read, i.e. takes the critical section in interrupt context (issue 8 item 5:
// what `ISR_onTick(counter.total())` did on a Cortex-M0). Built for the target, its object
// references the unlinkable guard, and cross_build.sh must reject it.
#include <cstdint>

#include "rwtacho/core/pulse_counter.hpp"

extern "C" {
void rwtacho_check_guard_enter();
void rwtacho_check_guard_exit();
}

namespace violation {
struct UnlinkableGuard {
  class Guard {
   public:
    Guard() { rwtacho_check_guard_enter(); }
    ~Guard() { rwtacho_check_guard_exit(); }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
  };
};
using Sync = rwtacho::core::CriticalSectionSync<UnlinkableGuard>;
rwtacho::core::PulseCounter<Sync> gCounter;
rwtacho::core::TickLatch<Sync> gLatch;
void tickIsr();
void tickIsr() { gLatch.ISR_onTick(gCounter.total()); }
}  // namespace violation
