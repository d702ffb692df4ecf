// The sampling task: called once per sampling tick (every Ts), it turns the tick's latched
// counter value into this sample's count mcnt, updates the estimator (moving average, eqs
// 14-16), checks the count against the error-bound monitor and fills the telemetry struct.
// Task context only; O(1) per step whatever the window length; no heap, no float.
#pragma once

#include <cstdint>

#include "rwtacho/core/band_monitor.hpp"
#include "rwtacho/core/capture_path.hpp"
#include "rwtacho/core/config.hpp"
#include "rwtacho/core/estimator.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/telemetry.hpp"
#include "rwtacho/model/fixed_point.hpp"

namespace rwtacho::core {

/// How the tacho is modelled by the monitor.
enum class TachoModel : std::uint8_t {
  Ideal,       ///< pulses exactly at k*360/P: healthy counts N..N+1
  Nonuniform,  ///< pulses within +-theta_e: N-1..N+2 (eq 20), refined by Table 8
};

/// Where the monitor's reference speed comes from.
enum class ReferenceSource : std::uint8_t {
  OwnAverage,  ///< the task's own moving average (previous samples, not the one checked)
  External,    ///< setExternalReference(): e.g. the commanded speed with its tracking error
};

/// Runtime configuration. Units are in the names; validate() checks every field.
struct TachoConfig {
  std::uint32_t pulsesPerRev;     ///< P, 1..256
  std::uint32_t samplePeriodUs;   ///< Ts in microseconds, 1000..2'000'000
  std::uint16_t windowSamples;    ///< Navg, 1..cfg::kMaxWindow
  std::uint8_t counterWidthBits;  ///< width of the counter latched per tick: 8..32
  TachoModel tachoModel;
  std::uint32_t thetaEMilliDeg;  ///< misplacement bound theta_e, millidegrees (Nonuniform)
  ReferenceSource referenceSource;
  std::uint32_t maxRpm;             ///< fastest the wheel can spin, rpm (plausibility, counter width)
  std::uint32_t maxAccelRpmPerSec;  ///< largest |dw/dt| the wheel can do, rpm/s (monitor drift allowance)
  std::uint16_t persistSamples;     ///< consecutive violations that latch a fault, >= 1
  std::uint16_t clearSamples;       ///< consecutive good samples that clear it, >= 1
  /// Bound on the tick-ISR timing of each sample boundary, microseconds, 0..samplePeriodUs/2:
  /// every instant the counter is latched lies within a window of this width around its nominal
  /// time (latency in [0, d], or jitter +-d/2). The band widens by d times the pulse rate.
  std::uint32_t tickTimingUs;
  /// Which estimator gives the speed and the monitor's reference. The capture kinds need a
  /// CapturePath (attachCapture); without one configure() rejects them (NoCaptureTimer).
  EstimatorKind estimator = EstimatorKind::MovingAverage;
};

enum class ConfigError : std::uint8_t {
  Ok,
  PulsesPerRevOutOfRange,
  SamplePeriodOutOfRange,
  WindowOutOfRange,
  CounterWidthOutOfRange,
  CounterTooNarrow,  ///< one period at maxRpm can wrap the counter
  ThetaEOutOfRange,  ///< theta_e must be below half a spacing... see validate()
  MaxRpmOutOfRange,
  AccelOutOfRange,
  PersistenceOutOfRange,
  TickTimingOutOfRange,       ///< tickTimingUs above samplePeriodUs / 2
  CountSpeedOutOfRange,       ///< one count in one period is beyond the RpmQ16 range (P x Ts < 1.832 ms)
  TachoModelOutOfRange,       ///< not a TachoModel enumerator
  ReferenceSourceOutOfRange,  ///< not a ReferenceSource enumerator
  EstimatorOutOfRange,        ///< not an EstimatorKind enumerator
  NoCaptureTimer,             ///< a capture estimator selected, but no CapturePath attached
  CaptureTimerOutOfRange,     ///< the capture timer cannot time one sampling period (wraps, out of range)
  CaptureThetaEOutOfRange,    ///< the capture estimators need theta_e < 180/P (e < 1 spacing)
};
inline constexpr ConfigError kLastConfigError = ConfigError::CaptureThetaEOutOfRange;

/// Short name of a ConfigError, for logs and telemetry decoders.
const char* configErrorName(ConfigError e);

/// The embedded default configuration (P = 18, Ts = 0.1 s, Navg = 18, theta_e = 1 deg).
TachoConfig defaultConfig();

/// Checks a configuration against the core's capacities (config.hpp).
/// theta_e may exceed 180/P (the band then widens beyond eq 20, model::countBand) but must stay
/// below one spacing 360/P, where a pulse could pass its neighbour's nominal position entirely.
[[nodiscard]] ConfigError validate(const TachoConfig& c);

/// Q16 constants derived once from a configuration (configure time, not per step).
struct DerivedConstants {
  std::uint64_t eQ16;                 ///< misplacement in spacings (0 for an ideal tacho)
  std::uint64_t accelQ16;             ///< drift of counts per period, per period
  std::uint32_t maxCountsPerPeriod;   ///< plausibility limit at maxRpm (+2 for the band)
  std::uint16_t maxPeriodsPerSample;  ///< longest span that neither wraps the counter nor is stale
  std::uint64_t timingQ16;            ///< tickTimingUs / samplePeriodUs in Q16 periods, rounded up
};
DerivedConstants derive(const TachoConfig& c);

template <typename Estimator = MovingAverageEstimator<cfg::kMaxWindow>>
class SpeedTask {
 public:
  /// Task context, at initialisation or reconfiguration: validates and applies `c` and restarts
  /// the estimator (its counts are in the old P and Ts). The fault latch and every fault counter
  /// are kept: fault history resets only by command (clearFault, resetFaultHistory).
  /// On error nothing changes: a running task keeps its configuration (status::kConfigRejected
  /// and TachoTelemetry::lastConfigError say so); a task never configured reports kNotConfigured.
  [[nodiscard]] ConfigError configure(const TachoConfig& c);

  /// Task context, by command: unlatches the fault (status::kFaultClearedByCommand until the
  /// next latch) and zeroes the current violation run. The counters and the monitor's held
  /// reference are kept: a fault that is still there latches again after persistSamples.
  void clearFault();
  /// Task context, by command: zeroes every fault counter and high-water mark of the telemetry.
  void resetFaultHistory();

  /// Task context. Reference for ReferenceSource::External: `rpm` (sign ignored, a tacho counts
  /// magnitude) with the tracking error bound `toleranceRpm`. Kept as a speed: configure()
  /// re-expresses it in counts of the new P and Ts.
  void setExternalReference(fx::RpmQ16 rpm, fx::RpmQ16 toleranceRpm);
  void clearExternalReference();

  /// Task context, once per sampling tick, with the tick latch's snapshot. O(1).
  const TachoTelemetry& step(const TickSample& tick);
  /// step() with a capture timer: `timerTick` is the capture timer's value latched at the same
  /// tick (a second TickLatch fed with the timer in the tick ISR). A pair from different ticks
  /// (an ISR between the two reads) is a torn snapshot: nothing is lost, the next tick covers it.
  /// O(1) per edge of the sample. Its own entry point (and stack budget, docs/targets.md): the
  /// capture estimators run after step()'s work, not inside it, so step() keeps its budget.
  const TachoTelemetry& sampleWithCapture(const TickSample& tick, const TickSample& timerTick);

  /// Task context, at initialisation: the platform's capture timer and edge ring (static
  /// storage, outlives the task), or nullptr for none. Takes effect at the next configure().
  void attachCapture(CapturePath* path) { attached_ = path; }
  /// Task context: the wheel's direction for the following samples (from the motor drive; a
  /// tacho without a direction signal cannot tell). Used by the capture estimators.
  void setRotation(Rotation r) { rotation_ = r; }
  /// The active capture path (nullptr with the moving average).
  const CapturePath* capture() const { return capture_; }

  const TachoTelemetry& telemetry() const { return tel_; }
  const TachoConfig& config() const { return cfg_; }
  const DerivedConstants& derived() const { return k_; }

 private:
  const TachoTelemetry& stepImpl(const TickSample& tick, const TickSample* timerTick);
  void breakWindow(std::uint32_t periods);
  Reference ownReference() const;
  void captureTelemetry(std::uint32_t& st);
  void captureSample();
  void convertExternalReference();

  TachoConfig cfg_{};
  DerivedConstants k_{};
  Estimator estimator_{};
  BandMonitor monitor_{};
  TachoTelemetry tel_{};
  Reference external_{false, 0U, 0U, 0U, 0U, 0U};
  // The held reference: the last window that never absorbed a flagged count, and the periods
  // since it ended. Used while the refilling window has no reference of its own.
  Reference held_{false, 0U, 0U, 0U, 0U, 0U};
  std::uint32_t heldGap_ = 0U;
  bool holding_ = false;
  fx::RpmQ16 externalRpm_{0};
  fx::RpmQ16 externalTolRpm_{0};
  bool externalSet_ = false;
  CapturePath* attached_ = nullptr;  // the platform's, if any
  CapturePath* capture_ = nullptr;   // attached_ while a capture estimator is configured
  Rotation rotation_ = Rotation::Forward;
  std::uint32_t lastMissing_ = 0U;
  std::uint32_t lastSpurious_ = 0U;
  std::uint32_t lastDropped_ = 0U;
  // what stepImpl leaves for the capture stage of sampleWithCapture (a counted sample)
  bool captureDue_ = false;
  CaptureSampleInput captureIn_{0U, 0U, 0U, 0U, Rotation::Forward, false, false};
  bool configured_ = false;
  bool primed_ = false;
  std::uint32_t lastSeq_ = 0U;
  std::uint32_t lastRaw_ = 0U;
};

}  // namespace rwtacho::core
