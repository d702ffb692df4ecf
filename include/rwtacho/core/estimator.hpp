// The estimator stage: between counting and monitoring (tacho edge -> ISR -> task -> estimator
// -> monitor -> telemetry). It turns counts into a speed and tells the monitor what count to
// expect next and how sure it is. The stage is a template parameter of SpeedTask, so a
// self-calibrating estimator (../shared/ROADMAP.md) replaces it without touching the rest.
//
// An Estimator provides:
//   void configure(const EstimatorConfig&);   task context
//   void restart();                           forget history (resync)
//   void update(uint32_t count, uint16_t periods);
//   Reference reference() const;              expectation for the next sample
//   uint64_t sumCounts() const; uint32_t sumPeriods() const; uint16_t fill() const; bool full() const;
#pragma once

#include <cstdint>

#include "rwtacho/core/config.hpp"
#include "rwtacho/core/moving_average.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/narrow_div.hpp"

namespace rwtacho::core {

/// What the monitor needs to know about the expected count of the next sample.
///
/// The true mean count per period over the next sample, x_true, satisfies
///   |x_true - xQ16| <= uQ16 + aQ16 * (lagPeriods + k) / 2     for a sample spanning k periods,
/// i.e. a base uncertainty plus a drift allowance for a reference that is `lagPeriods`/2 periods
/// older than the start of the sample (a moving average is centred half a window back).
struct Reference {
  bool valid;
  std::uint64_t xQ16;         ///< expected counts per period, Q16
  std::uint64_t uQ16;         ///< base uncertainty of xQ16, Q16 counts per period
  std::uint64_t aQ16;         ///< largest change of x per period (acceleration), Q16 counts
  std::uint32_t lagPeriods;   ///< twice the distance from the estimate's centre to the sample start
  std::uint32_t spanPeriods;  ///< periods the estimate was measured over (its boundaries carry tick
                              ///< timing error too); 0 for a reference not measured by the tacho
};

struct EstimatorConfig {
  std::uint16_t windowSamples;     ///< moving-average length (1..cfg::kMaxWindow)
  std::uint64_t eQ16;              ///< misplacement e = 2 theta_e P/360 in Q16 spacings (0: ideal tacho)
  std::uint64_t accelQ16;          ///< largest change of counts per period, per period, Q16
  std::uint16_t minSamplesForRef;  ///< the reference is valid once the window holds this many entries
};

/// Moving average over a window of counts (eqs 14-16): the paper's estimator.
///
/// Why its uncertainty is (1 + e) / W: the W counts of the window are the pulses in one interval
/// of length W*x spacings, so (model::countBand) their sum S satisfies
/// floor(W x - e) <= S <= ceil(W x + e), i.e. |S/W - x| < (1 + e)/W, whatever the misplacement
/// pattern and the phase. This holds for every W >= 1 and needs no statistics.
template <std::uint16_t Capacity = cfg::kMaxWindow>
class MovingAverageEstimator {
 public:
  void configure(const EstimatorConfig& c) {
    cfg_ = c;
    window_.reset(c.windowSamples);
  }
  void restart() { window_.reset(cfg_.windowSamples); }
  void update(std::uint32_t count, std::uint16_t periods) { window_.push(count, periods); }

  Reference reference() const {
    const std::uint32_t p = window_.sumPeriods();
    if (p == 0U || window_.fill() < cfg_.minSamplesForRef) {
      return Reference{false, 0U, 0U, 0U, 0U, 0U};
    }
    return Reference{true, meanQ16(), uncertaintyQ16(), cfg_.accelQ16, p, p};
  }
  /// The window's mean count per period, Q16, rounded down (+1 LSB in uncertaintyQ16). 0 when empty.
  std::uint64_t meanQ16() const {
    const std::uint32_t p = window_.sumPeriods();
    return p == 0U ? 0U : fx::divU64(window_.sumCounts() << fx::kFracBits, p);
  }
  /// (1 + e) / p rounded up, + 1 LSB for meanQ16's rounding: the bound of |true mean - meanQ16|.
  std::uint64_t uncertaintyQ16() const {
    const std::uint32_t p = window_.sumPeriods();
    return p == 0U ? 0U : fx::divU64(std::uint64_t{fx::kOne} + cfg_.eQ16 + p - 1U, p) + 1U;
  }

  std::uint64_t sumCounts() const { return window_.sumCounts(); }
  std::uint32_t sumPeriods() const { return window_.sumPeriods(); }
  std::uint16_t fill() const { return window_.fill(); }
  bool full() const { return window_.full(); }

 private:
  EstimatorConfig cfg_{1U, 0U, 0U, 1U};
  MovingWindow<Capacity> window_;
};

}  // namespace rwtacho::core
