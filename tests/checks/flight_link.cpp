// Flight rule: the flight core links into a bare-metal image with every allocator entry wrapped
// (-Wl,--wrap=malloc,... in tests/checks/cross_build.sh) and no __wrap_* defined, so any path to
// the heap from the core, the HAL contracts or the platform is a link error, not a promise.
// The image drives every entry point: configure, step, the ISR functions and the platform.
#include <cstdint>

#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/platform/platform.hpp"

namespace {
struct NoGuard {
  class Guard {
   public:
    Guard() = default;
  };
};
using LinkSync = rwtacho::core::CriticalSectionSync<NoGuard>;
rwtacho::core::PulseCounter<LinkSync> gCounter;
rwtacho::core::TickLatch<LinkSync> gLatch;
rwtacho::core::SpeedTask<> gTask;
}  // namespace

int main() {
  if (gTask.configure(rwtacho::core::defaultConfig()) != rwtacho::core::ConfigError::Ok) {
    return 1;
  }
  for (std::uint32_t i = 0U; i < 4U; ++i) {
    gCounter.ISR_onEdge();
    gCounter.ISR_onEdgeCaptured(i);
    gLatch.ISR_onTick(gCounter.ISR_total());
    (void)gTask.step(gLatch.read());
  }
  std::uint32_t seq = 0U;
  (void)rwtacho::platform::samplingTick().waitForTick(0U, 0U, seq);
  return static_cast<int>(rwtacho::platform::timeBase().nowUs() & 1U);
}
