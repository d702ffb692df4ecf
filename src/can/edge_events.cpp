// WHEEL_EDGES frames as edge-ring entries (can/edge_events.hpp).
#include "rwtacho/can/edge_events.hpp"

#include "rwtacho/can/protocol.hpp"
#include "rwtacho/can/signal_codec.hpp"

namespace rwtacho::can {

std::uint32_t edgesToCount(const hal::CanFrame& f, std::uint32_t reg, std::uint32_t wheelTotal, EdgeEvent (&out)[2]) {
  const auto first = static_cast<std::uint32_t>(getUnsigned(f, wheel_edges::kFirstEdge));
  const auto time = static_cast<std::uint32_t>(getUnsigned(f, wheel_edges::kEdgeTime));
  const auto delta = static_cast<std::uint32_t>(getUnsigned(f, wheel_edges::kNextDelta));
  const std::uint32_t step = (first - wheelTotal) & 0xFFFFU;  // edges after the total, mod 2^16
  std::uint32_t n = 0U;
  for (std::uint32_t k = 0U; k < (delta == 0U ? 1U : 2U); ++k) {
    const std::uint32_t s = (step + k) & 0xFFFFU;
    if (s == 0U || s >= 0x8000U) {
      continue;  // at or before the total: counted already
    }
    out[n].seq = reg + s;
    out[n].timeUs = k == 0U ? time : (time + delta - 1U) & 0xFFFFFFU;
    ++n;
  }
  return n;
}

}  // namespace rwtacho::can
