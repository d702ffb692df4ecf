// Instantiations of the interrupt-side templates, so that the flight-rule checks (no float, no
// heap, no recursion: tests/checks) see their object code.
#include "rwtacho/core/pulse_counter.hpp"

namespace rwtacho::core {
#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32
template class PulseCounter<AtomicSync>;
template class TickLatch<AtomicSync>;
#endif
}  // namespace rwtacho::core
