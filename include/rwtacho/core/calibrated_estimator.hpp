// The self-calibrating estimator: the moving average's window, with the two window ends placed
// on learned pulse positions and captured edge times instead of counted to the nearest pulse.
//
// Per sample (task context, after the monitor's verdict on the sample's count):
//   beginSample(direction, trainable)    a count the monitor flagged never trains the pattern
//   onEdge(e) for each edge of the sample (EdgeRing, in order)
//   endSample(count, periods, tick timer value)
//
// Why it beats the paper's remedy (eq 32, a window of whole revolutions): the M-method's error
// over a window is the position of the two window ends between pulses (one count) plus the
// misplacement of the two end pulses (e). Any estimator that sees only counts keeps the first
// term: the window's angle is only known to lie between two pulse positions at each end, an
// interval as wide as the two end gaps, up to (1 + e) spacings each (docs/accuracy.md shows the
// measured consequence). The captured edges remove the first term (the M/T method), and the
// learned pattern (pulse_positions.hpp) removes the second. What is left is one timer tick and
// the learned positions' bound.
//
// Claim: the calibrated M/T estimate is about its own span, the mean speed between the last
// healthy edge before the window's first tick and the last one before its end tick (within one
// gap of the window), with the bound of interval_speed.hpp: one timer tick, and the learned
// error of the two end pulses (e until both are learned, 0 when they are the same pulse). It is
// used when its claim is tighter than the moving average's (S/p +- (1 + e)/p, estimator.hpp);
// otherwise, and whenever no two edges are captured, the estimate and claim are the moving
// average's. So the claim is never wider than the moving average's. remainingMisplacementQ16()
// says how much of e the estimate still carries. For the monitor, reference() gives the lag of
// the span's centre, so the drift allowance covers the offset from the window.
// While the window holds a pulse the health check flagged (dead or spurious), the counts are
// wrong by those pulses and only the M/T interval (which numbers pulses past the fault) is used.
#pragma once

#include <cstdint>

#include "rwtacho/core/calibration_config.hpp"
#include "rwtacho/core/edge_track.hpp"
#include "rwtacho/core/estimator.hpp"
#include "rwtacho/core/moving_average.hpp"
#include "rwtacho/core/mt_method.hpp"
#include "rwtacho/core/pulse_positions.hpp"
#include "rwtacho/core/speed_estimate.hpp"

namespace rwtacho::core {

struct CalibratedConfig {
  std::uint32_t pulsesPerRev;      ///< P
  std::uint32_t samplePeriodUs;    ///< Ts
  std::uint32_t timerHz;           ///< capture timer frequency (same clock as the sampling tick)
  std::uint8_t timerBits;          ///< capture timer width, 16..32
  std::uint16_t windowSamples;     ///< W, 1..calcfg::kMaxWindow
  std::uint64_t eQ16;              ///< misplacement bound e = 2 theta_e P / 360, Q16 spacings
  std::uint64_t accelQ16;          ///< largest change of counts per period, per period, Q16
  std::uint64_t patternTolQ16;     ///< learned-position tolerance the timer cannot see, Q16 spacings
  std::uint64_t healthMarginQ16;   ///< pulse-health ratio margin, unlearned (Q16, 0.25 = 16'384)
  std::uint64_t learnedMarginQ16;  ///< pulse-health ratio margin, learned
};

enum class CalibratedConfigError : std::uint8_t {
  Ok,
  PulsesPerRev,
  SamplePeriod,
  Timer,  ///< frequency out of range, width not 16..32, or one period wraps the timer
  Window,
  ThetaE,  ///< e must be below 1 spacing (theta_e < 180/P)
};
CalibratedConfigError validate(const CalibratedConfig& c);

class CalibratedEstimator {
 public:
  /// Task context. On error the estimator stays unconfigured (every estimate invalid).
  CalibratedConfigError configure(const CalibratedConfig& c);
  /// Forget the window and the time chain (a resync); the learned pattern and the pulse
  /// numbering are kept (EdgeTrack::resync). Call prime() with the next tick.
  void restart();
  /// Forget the learned pattern too (a new wheel).
  void forgetPattern() { positions_.reset(); }
  /// The wheel went unseen (a gap): the pattern is kept but untrusted until re-measured.
  void suspectPattern() { positions_.suspectAll(); }

  /// Task context: the first tick (the start boundary of the first sample), as SpeedTask primes.
  void prime(std::uint32_t tickTimerRaw) { track_.onTick(tickTimerRaw); }
  void beginSample(Rotation dir, bool trainable) { track_.beginSample(dir, trainable); }
  void onEdge(const CapturedEdge& e) { track_.onEdge(e); }
  /// Task context, O(1): closes a sample that must not enter the window (the monitor flagged
  /// its count): the window restarts at this tick; the edge track (numbering, pulse health, the
  /// time chain) goes on, since the timer was read on time.
  void discardSample(std::uint32_t tickTimerRaw);
  /// Task context, O(1): closes the sample and computes the estimate.
  void endSample(std::uint32_t count, std::uint16_t periods, std::uint32_t tickTimerRaw);

  /// The last estimate: the window's mean speed with the claimed bound.
  const SpeedEstimate& estimate() const { return est_; }
  /// For the monitor (estimator.hpp): the expected count per period of the next sample.
  Reference reference() const { return referenceOf(est_); }
  /// The same for another estimate of this window (plain M/T, T-method): the lag of its
  /// centre behind the last tick; no reference before the window is full.
  Reference referenceOf(const SpeedEstimate& e) const;
  /// Misplacement the last window's ends still carried, Q16 spacings (e before learning).
  std::uint64_t remainingMisplacementQ16() const { return est_.valid ? est_.angleErrQ16 : cfg_.eQ16; }
  /// The plain M/T estimate of the same window (no learned offsets), for comparison.
  const SpeedEstimate& plainMt() const { return plain_; }
  /// The moving average's interval of the same window.
  const SpeedEstimate& movingAverage() const { return ma_; }

  const PulsePositions& positions() const { return positions_; }
  const EdgeTrack& track() const { return track_; }
  const PulseHealthStatus& health() const { return track_.health(); }
  std::uint64_t sumCounts() const { return window_.sumCounts(); }
  std::uint32_t sumPeriods() const { return window_.sumPeriods(); }
  std::uint16_t fill() const { return window_.fill(); }
  bool full() const { return window_.full(); }
  /// Samples whose two intervals did not overlap (a model assumption broken: counted, MA used).
  std::uint32_t inconsistencies() const { return inconsistencies_; }

 private:
  CalibratedConfig cfg_{};
  bool configured_ = false;
  PeriodTicks period_{0U};
  PulsePositions positions_;
  EdgeTrack track_;
  MovingWindow<calcfg::kMaxWindow> window_;
  SpeedEstimate est_ = kNoEstimate;
  SpeedEstimate plain_ = kNoEstimate;
  SpeedEstimate ma_ = kNoEstimate;
  std::uint32_t inconsistencies_ = 0U;
  std::uint32_t lastFaults_ = 0U;
  std::uint32_t faultHold_ = 0U;  // samples left whose window may hold a flagged pulse
};

}  // namespace rwtacho::core
