// The firmware's one wheel channel: the edge counter and tick latch the interrupts feed (through
// the board's ISR hooks, channel.cpp) and the sampling task that reads them. Statically allocated.
#pragma once

#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"

namespace rwtacho::demo {

core::PulseCounter<>& counter();
core::TickLatch<>& latch();
core::SpeedTask<>& task();

}  // namespace rwtacho::demo
