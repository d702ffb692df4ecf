// The edges of a WHEEL_EDGES frame (edge events: the wheel-clock time of each counted edge) as a
// capture timer's edge ring takes them: numbered in the flight node's own counter register, the
// one its tick latches, so the capture path's "edges numbered after the previous tick's value, up
// to this tick's" holds. No heap, no floating point.
#pragma once

#include <cstdint>

#include "rwtacho/hal/can_port.hpp"

namespace rwtacho::can {

struct EdgeEvent {
  std::uint32_t seq;     ///< the node's register value once this edge is counted
  std::uint32_t timeUs;  ///< wheel clock, modulo 2^24 us (a 24-bit capture timer at 1 MHz)
};

/// The edges of `f`, a WHEEL_EDGES frame already checked (checkFrame). `reg` is the node's
/// register while it holds the wheel total `wheelTotal` (the last WHEEL_COUNTER frame's): an edge
/// numbered n (the low 16 bits of its cumulative count) is then register value reg + (n - total),
/// taken modulo 2^16 as a signed step. Only edges the register has not counted yet (a step of
/// 1..32767) are returned: the wheel sends an edge's event before the counter frame that counts it,
/// so an edge at or before the total is a late or repeated frame. Returns how many (0..2).
std::uint32_t edgesToCount(const hal::CanFrame& f, std::uint32_t reg, std::uint32_t wheelTotal, EdgeEvent (&out)[2]);

}  // namespace rwtacho::can
