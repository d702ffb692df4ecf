// The stress firmware's channel: the counter and latch its interrupt feeds and the task it runs.
// The sync policy is the target's (AtomicSync on the Cortex-M4F), or, for the negative test
// (RWTACHO_STRESS_UNSYNCED), a policy that publishes the two words of a snapshot without any
// protocol, which the stress must catch tearing.
#pragma once

#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"

#if RWTACHO_STRESS_UNSYNCED
#include "unsynced_sync.hpp"
#endif

namespace rwtacho::stress {

#if RWTACHO_STRESS_UNSYNCED
using Sync = UnsyncedSync;
#else
using Sync = core::AtomicSync;
#endif

core::PulseCounter<Sync>& counter();
core::TickLatch<Sync>& latch();
core::SpeedTask<>& task();

}  // namespace rwtacho::stress
