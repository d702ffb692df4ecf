// Time base: a monotonic clock for timestamps and timeouts.
#pragma once

#include <cstdint>

#include "rwtacho/hal/status.hpp"

namespace rwtacho::hal {

class TimeBase {
 public:
  /// Any context (interrupt-safe), O(1), non-blocking. Monotonic microseconds since an
  /// arbitrary epoch; wraps at 2^64 (never, in practice).
  virtual std::uint64_t nowUs() const = 0;
  /// Resolution of nowUs() in nanoseconds (e.g. 1000 for a 1 MHz timer).
  virtual std::uint32_t resolutionNs() const = 0;

 protected:
  // Not deleted through the interface (backends are statically allocated): a protected
  // non-virtual destructor needs no deleting destructor, so no operator delete on bare metal.
  TimeBase() = default;
  ~TimeBase() = default;
  TimeBase(const TimeBase&) = default;
  TimeBase& operator=(const TimeBase&) = default;
};

}  // namespace rwtacho::hal
