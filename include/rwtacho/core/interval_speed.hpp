// Speed from an angle and the time it took, with its error bound: the arithmetic shared by the
// T-method, the M/T-method and the calibrated estimator.
//
// The wheel turned A spacings (Q16; 1 spacing = 360/P deg) in T timer ticks between two captured
// edges. The true angle is within A +- eA (pulse misplacement: eA <= e = 2 theta_e P / 360 for two
// arbitrary pulses, 0 for the same pulse a whole number of revolutions apart, twice the learned
// position's error once calibrated). Each capture is the timer value floor(t_true), so the true
// time is within (T - 1, T + 1) ticks. The mean speed over the interval in counts per sampling
// period (counts = spacings) is x = A Ts / T with Ts = samplePeriodUs * timerHz / 1e6 ticks, and
//     (A - eA) Ts / (T + 1)  <  x_true  <  (A + eA) Ts / (T - 1).
// The bound returned is the larger distance from x to either end, rounded up, +1 LSB for the
// rounding of x. Nothing else is assumed: no speed model, no statistics.
//
// Worked example: A = 18 spacings, eA = 0, T = 1'800'000 ticks at 1 MHz, Ts 0.1 s
// (100'000 ticks): x = 1 count/period (33.33 rpm at P 18, raw 65'536); the ends are
// 65'536 * 1.8e6 / (1.8e6 -+ 1) = 65'536 +- 0.036, rounded outwards to 65'537 and 65'535, so
// u = 1 + 1 LSB = 2 LSB (3e-5 counts, 1e-3 rpm).
#pragma once

#include <cstdint>

namespace rwtacho::core {

struct IntervalSpeed {
  bool valid;          ///< false when T < 2 ticks or the result does not fit
  std::uint64_t xQ16;  ///< mean speed over the interval, Q16 counts per sampling period
  std::uint64_t uQ16;  ///< |x_true - x| < uQ16
};

/// Ts in timer ticks as the exact ratio samplePeriodUs * timerHz / 1e6 (no rounding).
struct PeriodTicks {
  std::uint64_t num;  ///< samplePeriodUs * timerHz (< 2^49 for the accepted ranges)
  static constexpr std::uint64_t kDen = 1'000'000U;
};

/// Task context, O(1) (two 128-bit divisions with fixed 64-step loops).
IntervalSpeed intervalSpeed(std::uint64_t angleQ16, std::uint64_t angleErrQ16, std::uint64_t ticks, PeriodTicks period);

}  // namespace rwtacho::core
