// The node's estimate of the wheel's clock (can/wheel_clock.hpp).
#include "rwtacho/can/wheel_clock.hpp"

namespace rwtacho::can {

namespace {
constexpr std::uint32_t kMask = 0xFFFFFFU;
}

void WheelClock::observe(std::uint32_t edgeUs, std::uint64_t rxUs) {
  const std::uint32_t bound = (edgeUs - static_cast<std::uint32_t>(rxUs)) & kMask;
  if (!known_) {
    known_ = true;
    offsetUs_ = bound;
    lastRxUs_ = rxUs;
    return;
  }
  // slew down with the time since the last frame (a wheel clock slower than the node's)
  if (rxUs > lastRxUs_) {
    slewRemainder_ += (rxUs - lastRxUs_) * kSlewPpm;
    lastRxUs_ = rxUs;
    const std::uint64_t down = slewRemainder_ / 1000000U;
    slewRemainder_ %= 1000000U;
    offsetUs_ = (offsetUs_ - static_cast<std::uint32_t>(down > 0xFFFFU ? 0xFFFFU : down)) & kMask;
  }
  const std::uint32_t up = (bound - offsetUs_) & kMask;
  if (up != 0U && up < 0x800000U) {
    offsetUs_ = bound;  // a tighter bound
  }
}

std::uint32_t WheelClock::toWheel(std::uint64_t nodeUs) const {
  return (static_cast<std::uint32_t>(nodeUs) + offsetUs_) & kMask;
}

}  // namespace rwtacho::can
