// The flight node's estimate of the wheel's clock against its own: a wheel frame's edge happened
// before the frame was read, and that before it was received, so (edge time - receive time) is a
// lower bound of (wheel clock - node clock). The estimate follows the largest such bound, and
// slews down by at most kSlewPpm (a crystal's worst drift), so a wheel clock slower than the
// node's is followed, and the estimate stays within a few tens of us between tight bounds. No heap, no floating point.
#pragma once

#include <cstdint>

namespace rwtacho::can {

class WheelClock {
 public:
  static constexpr std::uint32_t kSlewPpm = 50U;
  /// An edge at wheel time `edgeUs` (mod 2^24) in a frame received at node time `rxUs`.
  void observe(std::uint32_t edgeUs, std::uint64_t rxUs);
  bool known() const { return known_; }
  /// Node time `nodeUs` on the wheel's clock (mod 2^24 us); meaningful once known().
  std::uint32_t toWheel(std::uint64_t nodeUs) const;
  void reset() { known_ = false; }

 private:
  bool known_ = false;
  std::uint32_t offsetUs_ = 0U;  // wheel - node, mod 2^24
  std::uint64_t lastRxUs_ = 0U;
  std::uint64_t slewRemainder_ = 0U;  // us * 1e6 not yet slewed
};

}  // namespace rwtacho::can
