// The counter_width effect's counter (counter_width.cpp): an n-bit counter that wraps, the
// engine's CounterModel for the effect.
#pragma once

#include <cstdint>

#include "rwtacho/effects/model_term.hpp"

namespace rwtacho::effects {

class WrappingCounter final : public CounterModel {
 public:
  explicit WrappingCounter(int bits = 1) : bits_(bits) {}
  /// The logged count plus the multiple of 2^bits nearest (expected - logged), never below it.
  std::int64_t unwrap(std::int64_t logged, double expected) const override;
  /// The expected count modulo 2^bits.
  double wrap(double expected) const override;

 private:
  int bits_;
};

}  // namespace rwtacho::effects
