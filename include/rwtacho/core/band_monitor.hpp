// The error-bound monitor: flags counts outside the band the model allows.
//
// For a reference x_r +- u (Reference, estimator.hpp) and misplacement e, a sample spanning k
// periods must count (model::fixed::countBandQ16)
//     floor(k x_r - U - e) <= mcnt <= ceil(k x_r + U + e),   U = k u + k a (lag + k) / 2 + J,
// where J = r d (1 + k / span) is the tick-timing term: each sample boundary is latched within
// d periods of its nominal instant (TachoConfig::tickTimingUs), which moves the angle by at most
// d times the pulse rate r (r bounded from the reference, at most the plausibility limit), once
// for this sample and once, scaled by k / span, for the window the reference was measured over.
// With e = 2 theta_e P / 360 and theta_e <= 180/P this is N-1..N+2 (eq 20) at worst and
// N..N+1 for an ideal tacho (e = 0), narrowed exactly as Table 8 says near the band edges.
//
// Guarantees (docs/flight-core.md, tested in tests/core/test_band_monitor.cpp):
//   * no false alarm: a healthy wheel (pulses within theta_e, speed within the reference's
//     uncertainty and acceleration bound, ticks within tickTimingUs) is never flagged;
//   * bounded miss: a count outside the true band floor(x-e)..ceil(x+e) by more than
//     ceil(2U) counts is always flagged.
// A fault is declared (status::kFaultLatched) after `persistSamples` consecutive violations and
// cleared after `clearSamples` consecutive good samples, or by command (clearFault).
#pragma once

#include <cstdint>

#include "rwtacho/core/estimator.hpp"
#include "rwtacho/model/equations.hpp"

namespace rwtacho::core {

struct MonitorConfig {
  std::uint64_t eQ16;            ///< misplacement in Q16 spacings; 0 for an ideal tacho
  std::uint16_t persistSamples;  ///< consecutive violations that latch the fault (>= 1)
  std::uint16_t clearSamples;    ///< consecutive good samples that clear it (>= 1)
  std::uint64_t timingQ16;       ///< tick timing bound d in Q16 periods (0: exact ticks)
  std::uint64_t maxRateQ16;      ///< largest pulse rate a healthy wheel has, Q16 counts per period
};

struct MonitorVerdict {
  bool checked;  ///< false when the reference was not valid
  bool low;
  bool high;
  std::uint32_t bandLo;
  std::uint32_t bandHi;
  std::uint64_t uncertaintyQ16;  ///< U for this sample, Q16 counts
};

/// How the fault latch was last released.
enum class FaultClear : std::uint8_t { None, BySamples, ByCommand };

class BandMonitor {
 public:
  /// Applies `c` and keeps the latch and every counter (history resets only by command).
  void configure(const MonitorConfig& c);
  /// Zeroes the latch, the current runs and every counter (a fresh monitor).
  void reset();
  /// By command: unlatches and zeroes the current runs; the counters are kept.
  void clearFault();
  /// By command: zeroes the counters and the high-water mark; the latch is kept.
  void resetHistory();
  /// Task context. O(1).
  MonitorVerdict check(std::uint32_t count, std::uint16_t periods, const Reference& ref);

  bool faultLatched() const { return latched_; }
  FaultClear lastClear() const { return lastClear_; }
  std::uint32_t violationsLow() const { return violationsLow_; }
  std::uint32_t violationsHigh() const { return violationsHigh_; }
  std::uint16_t consecutive() const { return consecutive_; }
  std::uint16_t maxConsecutive() const { return maxConsecutive_; }

 private:
  MonitorConfig cfg_{0U, 1U, 1U, 0U, 0U};
  bool latched_ = false;
  FaultClear lastClear_ = FaultClear::None;
  std::uint32_t violationsLow_ = 0U;
  std::uint32_t violationsHigh_ = 0U;
  std::uint16_t consecutive_ = 0U;
  std::uint16_t maxConsecutive_ = 0U;
  std::uint16_t goodRun_ = 0U;
};

}  // namespace rwtacho::core
