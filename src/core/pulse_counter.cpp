// Instantiations of the interrupt-side templates, so that the flight-rule checks (no float, no
// heap, no recursion: tests/checks) see their object code.
#include "rwtacho/core/pulse_counter.hpp"

namespace rwtacho::core {
template class PulseCounter<AtomicSync>;
template class TickLatch<AtomicSync>;
}  // namespace rwtacho::core
