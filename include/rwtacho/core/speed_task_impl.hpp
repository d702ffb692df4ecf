// Template definitions of SpeedTask (speed_task.hpp). Included by src/core/speed_task.cpp for the
// default estimator; include it yourself only to instantiate SpeedTask with another estimator.
#pragma once

#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/model/equations.hpp"

namespace rwtacho::core {

template <typename Estimator>
ConfigError SpeedTask<Estimator>::configure(const TachoConfig& c) {
  const ConfigError err = validate(c);
  if (err != ConfigError::Ok) {
    configured_ = false;
    tel_ = TachoTelemetry{};
    tel_.status = status::kNotConfigured;
    return err;
  }
  cfg_ = c;
  k_ = derive(c);
  estimator_.configure(EstimatorConfig{c.windowSamples, k_.eQ16, k_.accelQ16, c.windowSamples});
  monitor_.configure(MonitorConfig{k_.eQ16, c.persistSamples, c.clearSamples});
  tel_ = TachoTelemetry{};
  configured_ = true;
  primed_ = false;
  // The external reference is a speed; re-express it in counts of the new P and Ts.
  convertExternalReference();
  return ConfigError::Ok;
}

template <typename Estimator>
void SpeedTask<Estimator>::setExternalReference(fx::RpmQ16 rpm, fx::RpmQ16 toleranceRpm) {
  externalRpm_ = rpm;
  externalTolRpm_ = toleranceRpm;
  externalSet_ = true;
  convertExternalReference();
}

template <typename Estimator>
void SpeedTask<Estimator>::clearExternalReference() {
  externalSet_ = false;
  external_ = Reference{false, 0U, 0U, 0U, 0U};
}

template <typename Estimator>
void SpeedTask<Estimator>::convertExternalReference() {
  if (!externalSet_ || !configured_) {
    external_ = Reference{false, 0U, 0U, 0U, 0U};
    return;
  }
  const fx::CountQ16 x = model::fixed::mcntExactQ16(externalRpm_, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  const fx::CountQ16 u = model::fixed::mcntExactQ16(externalTolRpm_, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  // +2 LSB: both conversions round down
  external_ = Reference{true, x.raw, std::uint64_t{u.raw} + 2U, 0U, 0U};
}

template <typename Estimator>
void SpeedTask<Estimator>::restartWindow() {
  estimator_.restart();
}

template <typename Estimator>
const TachoTelemetry& SpeedTask<Estimator>::step(const TickSample& tick) {
  std::uint32_t st = 0U;
  if (!configured_) {
    tel_.status = status::kNotConfigured;
    return tel_;
  }
  if (!tick.consistent) {
    // No new data this step; the next consistent tick covers the gap exactly (the latch holds
    // the counter value of its own tick), so nothing is lost, only delayed.
    tel_.tornSnapshots = tel_.tornSnapshots == UINT32_MAX ? UINT32_MAX : tel_.tornSnapshots + 1U;
    tel_.status = status::kTornSnapshot | (tel_.status & status::kFaultLatched);
    return tel_;
  }
  if (!primed_) {
    lastSeq_ = tick.tickSeq;
    lastRaw_ = tick.counterRaw;
    primed_ = true;
    tel_.sampleIndex = tick.tickSeq;
    tel_.status = status::kResync;
    return tel_;
  }
  const std::uint32_t span = tick.tickSeq - lastSeq_;  // wrapping: tick numbers wrap at 2^32
  if (span == 0U) {
    tel_.duplicateTicks = tel_.duplicateTicks == UINT32_MAX ? UINT32_MAX : tel_.duplicateTicks + 1U;
    tel_.status = status::kDuplicateTick | (tel_.status & status::kFaultLatched);
    return tel_;
  }
  const std::uint32_t count = fx::wrappingDelta(tick.counterRaw, lastRaw_, cfg_.counterWidthBits);
  lastSeq_ = tick.tickSeq;
  lastRaw_ = tick.counterRaw;
  tel_.sampleIndex = tick.tickSeq;
  tel_.count = count;
  st |= status::kCountValid;

  if (span > 1U) {
    const std::uint32_t missed = span - 1U;
    tel_.overrunTicks = (UINT32_MAX - tel_.overrunTicks < missed) ? UINT32_MAX : tel_.overrunTicks + missed;
    st |= status::kOverrun;
  }
  if (span > k_.maxPeriodsPerSample) {
    // Too long a gap: the counter may have wrapped and the average is stale. Start again. The
    // count is reported for diagnosis but is not a sample (no kCountValid), and no stale average
    // is left next to an empty window.
    restartWindow();
    tel_.periods = span > UINT16_MAX ? UINT16_MAX : static_cast<std::uint16_t>(span);
    tel_.speedRpmQ16 = 0;
    tel_.avgSpeedRpmQ16 = 0;
    tel_.avgCountQ16 = 0U;
    tel_.refCountQ16 = 0U;
    tel_.refUncertaintyQ16 = 0U;
    tel_.windowFill = 0U;
    tel_.bandLo = 0U;
    tel_.bandHi = UINT32_MAX;
    tel_.status = (st & ~status::kCountValid) | status::kResync | (monitor_.faultLatched() ? status::kFaultLatched : 0U);
    return tel_;
  }
  const auto periods = static_cast<std::uint16_t>(span);
  tel_.periods = periods;

  const bool implausible = count > k_.maxCountsPerPeriod * periods;
  if (implausible) {
    tel_.implausibleCounts = tel_.implausibleCounts == UINT32_MAX ? UINT32_MAX : tel_.implausibleCounts + 1U;
    st |= status::kImplausibleCount;
  }

  // Monitor first, against a reference that does not contain this sample.
  const bool useExternal = cfg_.referenceSource == ReferenceSource::External;
  const Reference ref = useExternal ? external_ : estimator_.reference();
  const MonitorVerdict v = monitor_.check(count, periods, ref);
  if (useExternal) {
    st |= status::kExternalRef;
  }
  if (ref.valid) {
    st |= status::kRefValid;
  }
  if (v.checked) {
    st |= status::kBandChecked;
  }
  st |= v.low ? status::kBandLow : 0U;
  st |= v.high ? status::kBandHigh : 0U;
  st |= monitor_.faultLatched() ? status::kFaultLatched : 0U;
  tel_.refCountQ16 = ref.xQ16 > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(ref.xQ16);
  tel_.refUncertaintyQ16 = v.uncertaintyQ16 > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(v.uncertaintyQ16);
  tel_.bandLo = v.bandLo;
  tel_.bandHi = v.bandHi;
  tel_.violationsLow = monitor_.violationsLow();
  tel_.violationsHigh = monitor_.violationsHigh();
  tel_.consecutiveViolations = monitor_.consecutive();
  tel_.maxConsecutiveViolations = monitor_.maxConsecutive();

  // An implausible count (beyond maxRpm) would corrupt the average for a whole window. Leaving
  // it out is not enough: the window would then hold two disjoint stretches of rotation, and
  // both the (1 + e)/p bound (one interval) and the drift allowance (lag = p) would understate
  // the reference's error, so healthy samples after a burst could be flagged. Start again.
  if (implausible) {
    restartWindow();
    st |= status::kResync;
  } else {
    estimator_.update(count, periods);
  }
  tel_.windowFill = estimator_.fill();
  st |= estimator_.full() ? status::kWindowFull : 0U;

  const fx::RpmQ16 w = model::fixed::speedFromCountsQ16(count, periods, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  const fx::RpmQ16 wAvg = model::fixed::speedFromCountsQ16(estimator_.sumCounts(), estimator_.sumPeriods(),
                                                           cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  if (w.raw == fx::kRpmQ16Max || wAvg.raw == fx::kRpmQ16Max) {
    st |= status::kSpeedSaturated;
  }
  tel_.speedRpmQ16 = w.raw;
  tel_.avgSpeedRpmQ16 = wAvg.raw;
  const std::uint32_t p = estimator_.sumPeriods();
  const std::uint64_t avg = (p == 0U) ? 0U : (estimator_.sumCounts() << fx::kFracBits) / p;
  tel_.avgCountQ16 = avg > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(avg);
  tel_.status = st;
  return tel_;
}

}  // namespace rwtacho::core
