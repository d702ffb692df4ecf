// A capture timer's wrapping value extended to 64 bits in the task: each timestamp is taken
// relative to the previous one (fx::wrappingDelta), so a 16- or 32-bit timer never overflows
// the estimators. Valid as long as consecutive timestamps (edges and ticks, in order) are less
// than one timer wrap apart; the sampling tick guarantees that when Ts < 2^bits / f_timer,
// which CaptureConfig validation checks (t_method.hpp).
//
// Worked example, 16-bit timer: last 0xFFF0 -> extended 65'520; next raw 0x0010 is 32 ticks
// later -> extended 65'552.
#pragma once

#include <cstdint>

#include "rwtacho/model/fixed_point.hpp"

namespace rwtacho::core {

class CaptureClock {
 public:
  /// Task context. `widthBits` 16..32; the first timestamp after reset() sets the origin.
  void configure(std::uint8_t widthBits) {
    widthBits_ = widthBits;
    reset();
  }
  void reset() {
    primed_ = false;
    last_ = 0U;
    now_ = 0U;
  }
  /// Task context, O(1): the 64-bit time of `raw`, which must not be older than the previous one.
  std::uint64_t extend(std::uint32_t raw) {
    if (!primed_) {
      primed_ = true;
      last_ = raw;
      now_ = raw;
      return now_;
    }
    now_ += fx::wrappingDelta(raw, last_, widthBits_);
    last_ = raw;
    return now_;
  }
  std::uint64_t now() const { return now_; }

 private:
  std::uint8_t widthBits_ = 32U;
  bool primed_ = false;
  std::uint32_t last_ = 0U;
  std::uint64_t now_ = 0U;
};

}  // namespace rwtacho::core
