// The channel's state and the board's interrupt hooks (platform/mps2_an386 isr_hooks.hpp): the
// edge interrupt counts, the tick interrupt latches the count at the sample boundary. Nothing
// else runs in interrupt context.
#include "channel.hpp"

#include "rwtacho/platform/mps2_an386/isr_hooks.hpp"

namespace rwtacho::demo {

namespace {
// namespace scope, constant-initialised: no guard variable, no destructor registration
core::PulseCounter<> gCounter;
core::TickLatch<> gLatch;
core::SpeedTask<> gTask;
}  // namespace

core::PulseCounter<>& counter() { return gCounter; }
core::TickLatch<>& latch() { return gLatch; }
core::SpeedTask<>& task() { return gTask; }

}  // namespace rwtacho::demo

namespace rwtacho::platform::mps2 {

void ISR_onTachoEdge() { demo::gCounter.ISR_onEdge(); }
void ISR_onSamplingTick() { demo::gLatch.ISR_onTick(demo::gCounter.ISR_total()); }

}  // namespace rwtacho::platform::mps2
