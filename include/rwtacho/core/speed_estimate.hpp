// What the capture-timer estimators return: a speed with the bound they claim, and the time
// interval the claim refers to (the true mean speed over [fromTicks, toTicks] is within
// xQ16 +- uQ16). Plain data, for telemetry and for the accuracy benchmark.
#pragma once

#include <cstdint>

namespace rwtacho::core {

struct SpeedEstimate {
  bool valid;
  std::uint64_t xQ16;       ///< mean speed, Q16 counts (pulses) per sampling period
  std::uint64_t uQ16;       ///< claimed bound: |x_true - x| < uQ16
  std::uint64_t fromTicks;  ///< the interval the claim is about, extended timer ticks
  std::uint64_t toTicks;
  std::uint64_t angleErrQ16;  ///< misplacement left in the angle (e, 0, or the learned bound), Q16 spacings
};

inline constexpr SpeedEstimate kNoEstimate{false, 0U, 0U, 0U, 0U, 0U};

}  // namespace rwtacho::core
