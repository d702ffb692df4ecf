// Sampling task: configuration checks and the default instantiation of SpeedTask.
#include "rwtacho/core/speed_task.hpp"

#include "rwtacho/core/speed_task_impl.hpp"

namespace rwtacho::core {

const char* configErrorName(ConfigError e) {
  switch (e) {
    case ConfigError::Ok: return "ok";
    case ConfigError::PulsesPerRevOutOfRange: return "pulses_per_rev out of range (1..256)";
    case ConfigError::SamplePeriodOutOfRange: return "sample period out of range (1000..2000000 us)";
    case ConfigError::WindowOutOfRange: return "window out of range (1..kMaxWindow)";
    case ConfigError::CounterWidthOutOfRange: return "counter width out of range (8..32 bits)";
    case ConfigError::CounterTooNarrow: return "counter too narrow: one period at max_rpm wraps it";
    case ConfigError::ThetaEOutOfRange: return "theta_e out of range (0 .. < 360/P deg)";
    case ConfigError::MaxRpmOutOfRange: return "max_rpm out of range (1..32767)";
    case ConfigError::AccelOutOfRange: return "max_accel out of range (0..100000 rpm/s)";
    case ConfigError::PersistenceOutOfRange: return "persist/clear samples must be >= 1";
    case ConfigError::TickTimingOutOfRange: return "tick timing out of range (0 .. sample period / 2 us)";
    case ConfigError::CountSpeedOutOfRange: return "one count is beyond the speed format: P x Ts must be >= 1832 us";
    case ConfigError::TachoModelOutOfRange: return "tacho model is not Ideal or Nonuniform";
    case ConfigError::ReferenceSourceOutOfRange: return "reference source is not OwnAverage or External";
    case ConfigError::EstimatorOutOfRange: return "estimator is not MovingAverage, Calibrated, TMethod or MtMethod";
    case ConfigError::NoCaptureTimer: return "a capture-timer estimator needs a capture timer (none attached)";
    case ConfigError::CaptureTimerOutOfRange:
      return "capture timer out of range (1 kHz..200 MHz, 16..32 bits, one sample period shorter than a wrap)";
    case ConfigError::CaptureThetaEOutOfRange: return "capture estimators need theta_e below 180/P deg";
  }
  return "unknown";
}

TachoConfig defaultConfig() {
  return TachoConfig{cfg::kDefaultPulsesPerRev,
                     cfg::kDefaultSamplePeriodUs,
                     cfg::kDefaultWindow,
                     32U,
                     TachoModel::Nonuniform,
                     cfg::kDefaultThetaEMilliDeg,
                     ReferenceSource::OwnAverage,
                     6000U,
                     cfg::kDefaultMaxAccelRpmPerSec,
                     cfg::kDefaultPersistSamples,
                     cfg::kDefaultClearSamples,
                     cfg::kDefaultTickTimingUs};
}

namespace {
constexpr std::uint32_t kMaxAccelRpmPerSec = 100'000U;
// accel * P * Ts_us << 16 must fit in 64 bits
static_assert(std::uint64_t{kMaxAccelRpmPerSec} * cfg::kMaxPulsesPerRev * cfg::kMaxSamplePeriodUs <
                  (std::uint64_t{1} << (64U - fx::kFracBits)),
              "acceleration allowance overflows");

std::uint64_t maxCountsPerPeriod(const TachoConfig& c) {
  // ceil(maxRpm P (Ts + d) / 60) + 2: the most a healthy sample can count per period (countBand
  // with e < 2; a late tick d lengthens a sample by at most d)
  const std::uint64_t num =
      std::uint64_t{c.maxRpm} * c.pulsesPerRev * (std::uint64_t{c.samplePeriodUs} + c.tickTimingUs);
  return (num + model::fixed::kMicrosPerMinute - 1U) / model::fixed::kMicrosPerMinute + 2U;
}
}  // namespace

ConfigError validate(const TachoConfig& c) {
  if (c.tachoModel != TachoModel::Ideal && c.tachoModel != TachoModel::Nonuniform) {
    return ConfigError::TachoModelOutOfRange;
  }
  if (c.referenceSource != ReferenceSource::OwnAverage && c.referenceSource != ReferenceSource::External) {
    return ConfigError::ReferenceSourceOutOfRange;
  }
  if (c.estimator != EstimatorKind::MovingAverage && c.estimator != EstimatorKind::Calibrated &&
      c.estimator != EstimatorKind::TMethod && c.estimator != EstimatorKind::MtMethod) {
    return ConfigError::EstimatorOutOfRange;
  }
  if (c.pulsesPerRev < cfg::kMinPulsesPerRev || c.pulsesPerRev > cfg::kMaxPulsesPerRev) {
    return ConfigError::PulsesPerRevOutOfRange;
  }
  if (c.samplePeriodUs < cfg::kMinSamplePeriodUs || c.samplePeriodUs > cfg::kMaxSamplePeriodUs) {
    return ConfigError::SamplePeriodOutOfRange;
  }
  // One count in one period, 60 / (P Ts) rpm, must be below 32 768 rpm (RpmQ16): P Ts > 1831.05 us.
  if (std::uint64_t{c.pulsesPerRev} * c.samplePeriodUs * (std::uint64_t{cfg::kMaxRpm} + 1U) <=
      model::fixed::kMicrosPerMinute) {
    return ConfigError::CountSpeedOutOfRange;
  }
  if (c.tickTimingUs > c.samplePeriodUs / 2U) {
    return ConfigError::TickTimingOutOfRange;
  }
  if (c.windowSamples < 1U || c.windowSamples > cfg::kMaxWindow) {
    return ConfigError::WindowOutOfRange;
  }
  if (c.counterWidthBits < 8U || c.counterWidthBits > 32U) {
    return ConfigError::CounterWidthOutOfRange;
  }
  if (c.maxRpm < 1U || c.maxRpm > cfg::kMaxRpm) {
    return ConfigError::MaxRpmOutOfRange;
  }
  if (c.maxAccelRpmPerSec > kMaxAccelRpmPerSec) {
    return ConfigError::AccelOutOfRange;
  }
  if (c.persistSamples < 1U || c.clearSamples < 1U) {
    return ConfigError::PersistenceOutOfRange;
  }
  if (c.tachoModel == TachoModel::Nonuniform && std::uint64_t{c.thetaEMilliDeg} * c.pulsesPerRev >= 360'000U) {
    return ConfigError::ThetaEOutOfRange;
  }
  const std::uint64_t counterMax = (c.counterWidthBits >= 32U) ? 0xFFFFFFFFULL : ((1ULL << c.counterWidthBits) - 1U);
  if (maxCountsPerPeriod(c) > counterMax) {
    return ConfigError::CounterTooNarrow;
  }
  return ConfigError::Ok;
}

DerivedConstants derive(const TachoConfig& c) {
  DerivedConstants k{};
  k.eQ16 =
      (c.tachoModel == TachoModel::Nonuniform) ? model::fixed::misplacementQ16(c.thetaEMilliDeg, c.pulsesPerRev) : 0U;
  // a = alpha P Ts^2 / 60 counts per period per period, rounded up in both steps.
  const std::uint64_t perSecond =
      ((std::uint64_t{c.maxAccelRpmPerSec} * c.pulsesPerRev * c.samplePeriodUs) << fx::kFracBits) +
      model::fixed::kMicrosPerMinute - 1U;
  const std::uint64_t perPeriodPerSecond = perSecond / model::fixed::kMicrosPerMinute;
  k.accelQ16 = (perPeriodPerSecond * c.samplePeriodUs + 999'999U) / 1'000'000U;
  const std::uint64_t maxCount = maxCountsPerPeriod(c);
  k.maxCountsPerPeriod = static_cast<std::uint32_t>(maxCount);
  const std::uint64_t counterMax = (c.counterWidthBits >= 32U) ? 0xFFFFFFFFULL : ((1ULL << c.counterWidthBits) - 1U);
  const std::uint64_t unaliased = counterMax / maxCount;  // >= 1 after validate()
  k.maxPeriodsPerSample =
      static_cast<std::uint16_t>(unaliased < cfg::kMaxPeriodsPerSample ? unaliased : cfg::kMaxPeriodsPerSample);
  // d / Ts in Q16 periods, rounded up (<= 1/2 after validate())
  k.timingQ16 = (c.samplePeriodUs == 0U)
                    ? 0U
                    : ((std::uint64_t{c.tickTimingUs} << fx::kFracBits) + c.samplePeriodUs - 1U) / c.samplePeriodUs;
  return k;
}

template class SpeedTask<MovingAverageEstimator<cfg::kMaxWindow>>;

}  // namespace rwtacho::core
