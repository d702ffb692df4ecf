// The stress firmware's channel: the counter and latch its interrupt feeds and the task it runs.
// The sync policy is the target's (AtomicSync on the Cortex-M4F; CriticalSectionSync under
// PRIMASK on the Cortex-M0, which has no lock-free atomics), or, for the negative test
// (RWTACHO_STRESS_UNSYNCED), a policy that publishes the two words of a snapshot without any
// protocol, which the stress must catch tearing.
#pragma once

#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"

#if RWTACHO_STRESS_UNSYNCED
#include "unsynced_sync.hpp"
#elif !RWTACHO_HAVE_LOCK_FREE_ATOMIC32
#include "rwtacho/runtime/primask_guard.hpp"
#endif

namespace rwtacho::stress {

#if RWTACHO_STRESS_UNSYNCED
using Sync = UnsyncedSync;
#elif RWTACHO_HAVE_LOCK_FREE_ATOMIC32
using Sync = core::AtomicSync;
#else
using Sync = core::CriticalSectionSync<runtime::PrimaskCriticalSection>;
#endif

core::PulseCounter<Sync>& counter();
core::TickLatch<Sync>& latch();
core::SpeedTask<>& task();

}  // namespace rwtacho::stress
