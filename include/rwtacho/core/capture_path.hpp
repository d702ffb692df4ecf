// The capture-timer estimators behind the SpeedTask seam: the platform's edge ring and capture
// timer, and the estimator TachoConfig::estimator selects (calibrated, T or M/T), fed once per
// sample with that sample's edges after the monitor's verdict on its count.
//
//   tacho edge --ISR--> PulseCounter::ISR_onEdgeCaptured(t); EdgeRing::ISR_push(total, t)
//   tick       --ISR--> TickLatch::ISR_onTick(total); timer latch: ISR_onTick(timer at the tick)
//   task       -------> SpeedTask::step(tick, timerTick) -> CapturePath::sample(...)
//
// A platform with a capture timer owns one CapturePath (static storage: ~30 KiB, the edge
// history and the learned table) and hands it to SpeedTask::attachCapture(); a configuration
// that selects a capture estimator without one is rejected (ConfigError::NoCaptureTimer).
// The edges' sequence numbers and the tick's counter value must be the same counter (the edge
// total of PulseCounter), compared modulo TachoConfig::counterWidthBits: the edges of a sample
// are those numbered after the previous tick's value, up to this tick's.
#pragma once

#include <cstdint>

#include "rwtacho/core/calibrated_estimator.hpp"
#include "rwtacho/core/edge_ring.hpp"
#include "rwtacho/core/estimator.hpp"
#include "rwtacho/core/speed_estimate.hpp"

namespace rwtacho::core {

/// Which estimator builds the speed and the monitor's reference (TachoConfig::estimator).
enum class EstimatorKind : std::uint8_t {
  MovingAverage,  ///< the paper's: counts only, no capture timer needed (the default)
  Calibrated,     ///< M/T with learned pulse positions (calibrated_estimator.hpp)
  TMethod,        ///< T-method over one revolution of edges (t_method.hpp)
  MtMethod,       ///< plain M/T over the window (mt_method.hpp)
};

/// The platform's capture timer (same clock as the sampling tick).
struct CaptureTimer {
  std::uint32_t hz;   ///< 1 kHz .. 200 MHz
  std::uint8_t bits;  ///< 16..32
};

/// Why a capture estimator cannot run with a configuration.
enum class CaptureCheck : std::uint8_t {
  Ok,
  TimerOutOfRange,   ///< frequency or width out of range, or one sampling period wraps the timer
  ThetaEOutOfRange,  ///< e = 2 theta_e P/360 must be below one spacing (theta_e < 180/P)
};

/// What SpeedTask tells the capture path about one sample.
struct CaptureSampleInput {
  std::uint32_t counterRaw;    ///< the tick's counter value (the edge total at the tick)
  std::uint32_t count;         ///< this sample's count
  std::uint16_t periods;       ///< periods it spans
  std::uint32_t tickTimerRaw;  ///< the capture timer's value at the tick
  Rotation direction;          ///< direction of the wheel during the sample
  bool trainable;              ///< the monitor passed the count (never a flagged count)
  bool restart;                ///< the window restarts here (flagged, implausible: SpeedTask::breakWindow)
};

class CapturePath {
 public:
  CapturePath(EdgeRing<>& ring, CaptureTimer timer) : ring_(&ring), timer_(timer) {}

  /// Task context, no state change: can `kind` run with this timer, P, Ts, window and e?
  CaptureCheck check(EstimatorKind kind, std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs,
                     std::uint16_t windowSamples, std::uint64_t eQ16) const;
  /// Task context, after check() said Ok. Forgets the learned pattern (P or e may have changed).
  void configure(EstimatorKind kind, std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs,
                 std::uint16_t windowSamples, std::uint64_t eQ16, std::uint64_t accelQ16,
                 std::uint8_t counterWidthBits);
  /// Task context: the first tick after configure or a resync. Drops the edges queued so far
  /// (their times may be older than one timer wrap) and starts the time chain at this tick.
  void prime(std::uint32_t counterRaw, std::uint32_t tickTimerRaw);
  /// Task context: a gap too long to time (SpeedTask resync); prime() with the next tick.
  void resync();
  /// Task context, O(1) per edge (at most the ring's capacity): the sample's edges, then the tick.
  void sample(const CaptureSampleInput& in);

  /// The selected estimator's last estimate and its claim (kNoEstimate before one).
  const SpeedEstimate& estimate() const { return est_; }
  /// The selected estimator's expectation for the next sample (the monitor's reference).
  Reference reference() const { return ref_; }
  /// Misplacement the estimate's two end pulses still carry, Q16 spacings (e until learned).
  std::uint64_t remainingMisplacementQ16() const { return est_.valid ? est_.angleErrQ16 : eQ16_; }
  const PulseHealthStatus& health() const { return cal_.health(); }
  bool patternLearned() const { return cal_.positions().allConverged(); }
  /// Edges the ring dropped since power-on (wrapping).
  std::uint32_t ringDrops() const { return ring_->dropped(); }
  EstimatorKind kind() const { return kind_; }
  const CalibratedEstimator& calibrated() const { return cal_; }

 private:
  void drain();
  std::uint32_t feedEdges(std::uint32_t counterRaw);

  EdgeRing<>* ring_;
  CaptureTimer timer_;
  EstimatorKind kind_ = EstimatorKind::Calibrated;
  std::uint32_t pulsesPerRev_ = 1U;
  std::uint64_t eQ16_ = 0U;
  std::uint32_t counterMask_ = 0xFFFFFFFFU;
  std::uint32_t lastRaw_ = 0U;
  PeriodTicks period_{1U};
  CalibratedEstimator cal_;
  SpeedEstimate est_ = kNoEstimate;
  Reference ref_{false, 0U, 0U, 0U, 0U, 0U};
};

}  // namespace rwtacho::core
