// The stress channel's state and the independent tally (statically allocated, constant-initialised).
#include "channel.hpp"

#include "tally.hpp"

namespace rwtacho::stress {

namespace {
core::PulseCounter<Sync> gCounter;
core::TickLatch<Sync> gLatch;
core::SpeedTask<> gTask;
Tally gTally{};
}  // namespace

core::PulseCounter<Sync>& counter() { return gCounter; }
core::TickLatch<Sync>& latch() { return gLatch; }
core::SpeedTask<>& task() { return gTask; }
Tally& tally() { return gTally; }

}  // namespace rwtacho::stress
