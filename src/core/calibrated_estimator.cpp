// Self-calibrating estimator (include/rwtacho/core/calibrated_estimator.hpp).
#include "rwtacho/core/calibrated_estimator.hpp"

#include "rwtacho/model/fixed_point.hpp"

namespace rwtacho::core {

CalibratedConfigError validate(const CalibratedConfig& c) {
  if (c.pulsesPerRev < 1U || c.pulsesPerRev > calcfg::kMaxPulses) {
    return CalibratedConfigError::PulsesPerRev;
  }
  if (c.samplePeriodUs < cfg::kMinSamplePeriodUs || c.samplePeriodUs > cfg::kMaxSamplePeriodUs) {
    return CalibratedConfigError::SamplePeriod;
  }
  if (c.timerHz < calcfg::kMinTimerHz || c.timerHz > calcfg::kMaxTimerHz || c.timerBits < 16U || c.timerBits > 32U) {
    return CalibratedConfigError::Timer;
  }
  // one sampling period (and one edge interval inside it) must be shorter than one timer wrap
  const std::uint64_t periodTicks = (std::uint64_t{c.samplePeriodUs} * c.timerHz + 999'999U) / 1'000'000U;
  if (periodTicks >= (std::uint64_t{1} << c.timerBits)) {
    return CalibratedConfigError::Timer;
  }
  if (c.windowSamples < 1U || c.windowSamples > calcfg::kMaxWindow) {
    return CalibratedConfigError::Window;
  }
  if (c.eQ16 >= fx::kOne) {
    return CalibratedConfigError::ThetaE;
  }
  return CalibratedConfigError::Ok;
}

CalibratedConfigError CalibratedEstimator::configure(const CalibratedConfig& c) {
  const CalibratedConfigError err = validate(c);
  configured_ = err == CalibratedConfigError::Ok;
  if (!configured_) {
    est_ = kNoEstimate;
    return err;
  }
  cfg_ = c;
  period_ = PeriodTicks{std::uint64_t{c.samplePeriodUs} * c.timerHz};
  positions_.configure(c.pulsesPerRev, c.patternTolQ16);
  track_.configure(EdgeTrackConfig{c.pulsesPerRev, c.timerBits, c.eQ16, c.healthMarginQ16, c.learnedMarginQ16,
                                   c.accelQ16, period_.num},
                   &positions_);
  track_.reset();
  lastFaults_ = 0U;
  faultHold_ = 0U;
  restart();
  return err;
}

void CalibratedEstimator::restart() {
  track_.resync();
  window_.reset(cfg_.windowSamples);
  est_ = kNoEstimate;
  plain_ = kNoEstimate;
  ma_ = kNoEstimate;
}

void CalibratedEstimator::discardSample(std::uint32_t tickTimerRaw) {
  if (!configured_) {
    return;
  }
  track_.onTick(tickTimerRaw);
  window_.reset(cfg_.windowSamples);
  est_ = kNoEstimate;
  plain_ = kNoEstimate;
  ma_ = kNoEstimate;
}

void CalibratedEstimator::endSample(std::uint32_t count, std::uint16_t periods, std::uint32_t tickTimerRaw) {
  if (!configured_) {
    return;
  }
  window_.push(count, periods);
  track_.onTick(tickTimerRaw);
  const Boundary end = track_.boundary(0U);
  const Boundary start = track_.boundary(window_.fill());

  // The moving average's interval: |S/p - x| < (1 + e)/p for every tacho (estimator.hpp).
  const std::uint32_t p = window_.sumPeriods();
  ma_ = kNoEstimate;
  if (p > 0U && start.valid) {
    const std::uint64_t x = (window_.sumCounts() << fx::kFracBits) / p;
    const std::uint64_t u = (std::uint64_t{fx::kOne} + cfg_.eQ16 + p - 1U) / p + 1U;
    ma_ = SpeedEstimate{true, x, u, start.tickTicks, end.tickTicks, cfg_.eQ16};
  }
  // The M/T intervals are about their own span [t_a, t_b] (the edges before the window's two
  // ticks): no acceleration allowance is needed for a claim about that span.
  const MtParams mt{window_.fill(), period_, 0U};
  plain_ = mtEstimate(track_, mt, nullptr);
  const SpeedEstimate cal = mtEstimate(track_, mt, &positions_);

  if (track_.health().faults != lastFaults_) {
    lastFaults_ = track_.health().faults;
    faultHold_ = std::uint32_t{cfg_.windowSamples} + 1U;
  }
  if (faultHold_ > 0U) {
    --faultHold_;
    est_ = cal;  // the counts hold the flagged pulses; the edge numbering does not
    return;
  }
  // never a wider claim than the moving average's
  est_ = (cal.valid && (!ma_.valid || cal.uQ16 <= ma_.uQ16)) ? cal : ma_;
}

Reference CalibratedEstimator::referenceOf(const SpeedEstimate& e) const {
  if (!e.valid || !window_.full()) {
    return Reference{false, 0U, 0U, 0U, 0U, 0U};
  }
  // lag: twice the distance from the estimate's centre to the end of the last sample, periods
  const std::uint64_t centre = e.fromTicks + (e.toTicks - e.fromTicks) / 2U;
  const std::uint64_t now = track_.boundary(0U).tickTicks;
  const std::uint64_t lagTicks = now > centre ? 2U * (now - centre) : 0U;
  const std::uint64_t lag = (lagTicks * PeriodTicks::kDen + period_.num - 1U) / period_.num;
  // span: the moving average's boundaries are ticks (their timing error counts); the M/T span's
  // are captured edges, timed by the capture timer itself
  const bool fromTicks = e.fromTicks == ma_.fromTicks && e.toTicks == ma_.toTicks;
  return Reference{true,
                   e.xQ16,
                   e.uQ16,
                   cfg_.accelQ16,
                   lag > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(lag),
                   fromTicks ? window_.sumPeriods() : 0U};
}

}  // namespace rwtacho::core
