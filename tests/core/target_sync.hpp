// The handoff policy a platform of this target uses by default, for the tests that are about
// the ISR/task classes rather than one policy: AtomicSync where 32-bit atomics are lock-free,
// else (Cortex-M0) CriticalSectionSync with the counting fake guard.
#pragma once

#include "fakes/counting_critical_section.hpp"
#include "rwtacho/core/sync.hpp"

namespace rwtacho::testing {
#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32
using TargetSync = core::AtomicSync;
#else
using TargetSync = core::CriticalSectionSync<fakes::CountingCriticalSection>;
#endif
}  // namespace rwtacho::testing
