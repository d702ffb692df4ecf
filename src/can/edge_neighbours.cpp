// Recently counted edges and the count at a tick's wheel-clock instant (can/edge_neighbours.hpp).
#include "rwtacho/can/edge_neighbours.hpp"

#include "rwtacho/can/protocol.hpp"
#include "rwtacho/can/signal_codec.hpp"

namespace rwtacho::can {

namespace {
constexpr std::uint32_t kTimeMask = 0xFFFFFFU;  // wheel clock, 24 bits
constexpr std::uint32_t kMaxDistance = 0x3FFU;  // TEL_EDGES' 10-bit distances

/// The signed wrapping difference a - b of two 24-bit times.
std::int32_t diff24(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t d = (a - b) & kTimeMask;
  return d >= 0x800000U ? static_cast<std::int32_t>(d) - 0x1000000 : static_cast<std::int32_t>(d);
}
std::uint32_t encodeDistance(std::int32_t d) {  // d > 0
  return static_cast<std::uint32_t>(d) >= kMaxDistance - 1U ? kMaxDistance : static_cast<std::uint32_t>(d) + 1U;
}
}  // namespace

void KnownEdges::record(std::uint32_t number, std::uint32_t timeUs) {
  slots_[number % kSlots] = Slot{number, timeUs & kTimeMask, true};
}

void KnownEdges::recordEvents(const hal::CanFrame& f, std::uint32_t wheelTotal) {
  const auto first = static_cast<std::uint32_t>(getUnsigned(f, wheel_edges::kFirstEdge));
  const auto time = static_cast<std::uint32_t>(getUnsigned(f, wheel_edges::kEdgeTime));
  const auto delta = static_cast<std::uint32_t>(getUnsigned(f, wheel_edges::kNextDelta));
  // the 16-bit number as a signed step from the total (events come before the frame that counts them)
  const std::uint32_t step = (first - wheelTotal) & 0xFFFFU;
  const std::uint32_t number = step < 0x8000U ? wheelTotal + step : wheelTotal - (0x10000U - step);
  record(number, time);
  if (delta != 0U) {
    record(number + 1U, time + delta - 1U);
  }
}

bool KnownEdges::find(std::uint32_t number, std::uint32_t& timeUs) const {
  const Slot& s = slots_[number % kSlots];
  if (!s.valid || s.number != number) {
    return false;
  }
  timeUs = s.timeUs;
  return true;
}

TickInstant KnownEdges::countAt(std::uint32_t instantUs, std::uint32_t n, std::uint32_t edgeUs) const {
  TickInstant r{};
  r.instantUs = instantUs & kTimeMask;
  // walk from edge n to the last edge before the instant (bounded), then the first after it
  std::uint32_t last = n, lastUs = edgeUs & kTimeMask;
  std::int32_t d = diff24(lastUs, r.instantUs);
  for (std::uint32_t i = 0U; d > 0 && i <= kMaxStep; ++i) {  // edge `last` after the instant: back
    --last;
    if (!find(last, lastUs)) {
      return r;
    }
    d = diff24(lastUs, r.instantUs);
  }
  std::uint32_t nextUs = 0U;
  for (std::uint32_t i = 0U; d < 0 && i <= kMaxStep; ++i) {
    if (!find(last + 1U, nextUs)) {
      return r;
    }
    const std::int32_t dn = diff24(nextUs, r.instantUs);
    if (dn >= 0) {
      if (dn == 0) {
        return r;  // an edge at the instant's microsecond: which side is not known
      }
      const auto step = static_cast<std::int32_t>(last - n);
      if (step < -static_cast<std::int32_t>(kMaxStep) || step > static_cast<std::int32_t>(kMaxStep)) {
        return r;
      }
      r.step = step;
      r.beforeUs = encodeDistance(-d);
      r.afterUs = encodeDistance(dn);
      return r;
    }
    ++last;
    lastUs = nextUs;
    d = dn;
  }
  return r;  // an edge at the instant, or more than kMaxStep edges away
}

void KnownEdges::clear() { slots_ = {}; }

}  // namespace rwtacho::can
