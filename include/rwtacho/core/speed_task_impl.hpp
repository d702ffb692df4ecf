// Template definitions of SpeedTask (speed_task.hpp). Included by src/core/speed_task.cpp for the
// default estimator; include it yourself only to instantiate SpeedTask with another estimator.
#pragma once

#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/narrow_div.hpp"

namespace rwtacho::core {

namespace detail {
/// Q16 counts per period -> RpmQ16: x 60e6 / (P Ts_us), rounded down, saturated.
constexpr std::int32_t rpmFromCountQ16(std::uint64_t xQ16, std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs) {
  constexpr std::uint64_t kMaxX = std::uint64_t{1} << 37;  // x 60e6 < 2^63
  const std::uint64_t x = xQ16 > kMaxX ? kMaxX : xQ16;
  const std::uint64_t q = (x * model::fixed::kMicrosPerMinute) / (std::uint64_t{pulsesPerRev} * samplePeriodUs);
  return q > static_cast<std::uint64_t>(INT32_MAX) ? INT32_MAX : static_cast<std::int32_t>(q);
}
static_assert(rpmFromCountQ16(std::uint64_t{3} << 15, 18U, 100'000U) == 3'276'800,
              "1.5 counts at P 18, Ts 0.1 s: 50 rpm");

constexpr std::uint32_t saturatingAdd(std::uint32_t a, std::uint32_t b, std::uint32_t limit) {
  return (a >= limit || limit - a < b) ? limit : a + b;
}
}  // namespace detail

template <typename Estimator>
ConfigError SpeedTask<Estimator>::configure(const TachoConfig& c) {
  ConfigError err = validate(c);
  if (err == ConfigError::Ok && c.estimator != EstimatorKind::MovingAverage) {
    const std::uint64_t e = derive(c).eQ16;
    if (attached_ == nullptr) {
      err = ConfigError::NoCaptureTimer;
    } else {
      const CaptureCheck cc = attached_->check(c.estimator, c.pulsesPerRev, c.samplePeriodUs, c.windowSamples, e);
      err = cc == CaptureCheck::TimerOutOfRange    ? ConfigError::CaptureTimerOutOfRange
            : cc == CaptureCheck::ThetaEOutOfRange ? ConfigError::CaptureThetaEOutOfRange
                                                   : ConfigError::Ok;
    }
  }
  tel_.lastConfigError = static_cast<std::uint16_t>(err);
  if (err != ConfigError::Ok) {
    // F Prime parameter convention: a rejected value leaves the running one in force.
    tel_.status =
        (configured_ ? (tel_.status & ~status::kNotConfigured) : status::kNotConfigured) | status::kConfigRejected;
    return err;
  }
  cfg_ = c;
  k_ = derive(c);
  estimator_.configure(EstimatorConfig{c.windowSamples, k_.eQ16, k_.accelQ16, c.windowSamples});
  const MonitorConfig mc{k_.eQ16, c.persistSamples, c.clearSamples, k_.timingQ16,
                         std::uint64_t{k_.maxCountsPerPeriod} << fx::kFracBits};
  monitor_.configure(mc);  // keeps the latch and the counters
  capture_ = (c.estimator == EstimatorKind::MovingAverage) ? nullptr : attached_;
  if (capture_ != nullptr) {
    capture_->configure(c.estimator, c.pulsesPerRev, c.samplePeriodUs, c.windowSamples, k_.eQ16, k_.accelQ16,
                        c.counterWidthBits);
    lastMissing_ = capture_->health().missingPulses;
    lastSpurious_ = capture_->health().spuriousEdges;
    lastDropped_ = capture_->health().droppedEdges;
  }
  tel_.estimatorKind = static_cast<std::uint8_t>(c.estimator);
  if (!configured_) {
    monitor_.reset();
  }
  // The estimator's counts (and a held reference) are in the old P and Ts: start again. The
  // fault counters and the latch are history and stay.
  holding_ = false;
  heldGap_ = 0U;
  held_ = Reference{false, 0U, 0U, 0U, 0U, 0U};
  tel_.status = monitor_.faultLatched() ? status::kFaultLatched : 0U;
  tel_.windowFill = 0U;
  tel_.heldGapPeriods = 0U;
  configured_ = true;
  primed_ = false;
  // The external reference is a speed; re-express it in counts of the new P and Ts.
  convertExternalReference();
  return ConfigError::Ok;
}

template <typename Estimator>
void SpeedTask<Estimator>::clearFault() {
  monitor_.clearFault();
  tel_.status &= ~status::kFaultLatched;
  tel_.consecutiveViolations = 0U;
}

template <typename Estimator>
void SpeedTask<Estimator>::resetFaultHistory() {
  monitor_.resetHistory();
  tel_.violationsLow = 0U;
  tel_.violationsHigh = 0U;
  tel_.maxConsecutiveViolations = monitor_.maxConsecutive();
  tel_.overrunTicks = 0U;
  tel_.duplicateTicks = 0U;
  tel_.tornSnapshots = 0U;
  tel_.implausibleCounts = 0U;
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
  external_ = Reference{false, 0U, 0U, 0U, 0U, 0U};
}

template <typename Estimator>
void SpeedTask<Estimator>::convertExternalReference() {
  if (!externalSet_ || !configured_) {
    external_ = Reference{false, 0U, 0U, 0U, 0U, 0U};
    return;
  }
  // 64-bit Q16: up to 32 767 rpm at P 256, Ts 2 s (279 612 counts) and beyond without saturating.
  const std::uint64_t x = model::fixed::mcntExactQ16Wide(externalRpm_, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  const std::uint64_t u = model::fixed::mcntExactQ16Wide(externalTolRpm_, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  // +2 LSB: both conversions round down
  external_ = Reference{true, x, u + 2U, 0U, 0U, 0U};
}

template <typename Estimator>
Reference SpeedTask<Estimator>::ownReference() const {
  const Reference r = estimator_.reference();
  if (capture_ != nullptr) {
    // The capture estimator's claim when it is the tighter allowance for the next sample (u and
    // the drift over lag; either is a bound, so the monitor may use the smaller).
    const Reference c = capture_->reference();
    if (c.valid && (!r.valid || 2U * c.uQ16 + c.aQ16 * c.lagPeriods <= 2U * r.uQ16 + r.aQ16 * r.lagPeriods)) {
      return c;
    }
  }
  if (r.valid || !holding_) {
    return r;
  }
  // The held window, aged: the sample starts heldGap_ periods after that window ended.
  Reference h = held_;
  h.lagPeriods = held_.lagPeriods + 2U * heldGap_;
  return h;
}

template <typename Estimator>
void SpeedTask<Estimator>::breakWindow(std::uint32_t periods) {
  // A sample that must not enter the estimator (flagged, implausible, or a gap too long to
  // know): the window restarts so it stays one interval of rotation, and the monitor keeps the
  // last clean reference, aged by the time since (the band widens at maxAccel, no faster).
  if (!holding_) {
    const Reference r = estimator_.reference();
    if (r.valid) {
      held_ = r;
      heldGap_ = 0U;
      holding_ = true;
    }
  }
  if (holding_) {
    heldGap_ = detail::saturatingAdd(heldGap_, periods, cfg::kMaxHoldPeriods);
  }
  estimator_.restart();
}

template <typename Estimator>
const TachoTelemetry& SpeedTask<Estimator>::step(const TickSample& tick) {
  return stepImpl(tick, nullptr);
}

template <typename Estimator>
const TachoTelemetry& SpeedTask<Estimator>::sampleWithCapture(const TickSample& tick, const TickSample& timerTick) {
  static_cast<void>(stepImpl(tick, &timerTick));
  if (captureDue_) {
    captureDue_ = false;
    captureSample();
  }
  return tel_;
}

template <typename Estimator>
void SpeedTask<Estimator>::captureSample() {
  // After the verdict (stepImpl): a flagged or implausible count (or any count while a fault is
  // latched) never trains the learned pattern, and restarts the capture window too.
  capture_->sample(captureIn_);
  std::uint32_t st = 0U;
  const SpeedEstimate& ce = capture_->estimate();
  if (ce.valid) {
    st |= status::kCaptureEstimate;
    tel_.estCountQ16 = ce.xQ16;
    tel_.estUncertaintyQ16 = ce.uQ16;
    tel_.remainingMisplacementQ16 = capture_->remainingMisplacementQ16();
    tel_.estSpeedRpmQ16 = detail::rpmFromCountQ16(ce.xQ16, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  }
  captureTelemetry(st);
  tel_.status |= st;
}

template <typename Estimator>
void SpeedTask<Estimator>::captureTelemetry(std::uint32_t& st) {
  if (capture_ == nullptr) {
    return;
  }
  const PulseHealthStatus& h = capture_->health();
  st |= (h.missingPulses != lastMissing_) ? status::kPulseMissing : 0U;
  st |= (h.spuriousEdges != lastSpurious_) ? status::kPulseSpurious : 0U;
  st |= (h.droppedEdges != lastDropped_) ? status::kEdgesDropped : 0U;
  st |= capture_->patternLearned() ? status::kPatternLearned : 0U;
  lastMissing_ = h.missingPulses;
  lastSpurious_ = h.spuriousEdges;
  lastDropped_ = h.droppedEdges;
  tel_.missingPulses = h.missingPulses;
  tel_.spuriousEdges = h.spuriousEdges;
  tel_.droppedEdges = h.droppedEdges;
  tel_.pulseFaultEdge = h.lastFaultEdge;
  tel_.pulseFaultIndex = h.lastFaultPulse;
  tel_.pulseFaultKind = static_cast<std::uint8_t>(h.lastFault);
}

template <typename Estimator>
const TachoTelemetry& SpeedTask<Estimator>::stepImpl(const TickSample& tick, const TickSample* timerTick) {
  std::uint32_t st = 0U;
  captureDue_ = false;
  const std::uint32_t sticky = tel_.status & status::kConfigRejected;
  if (!configured_) {
    tel_.status = status::kNotConfigured | sticky;
    return tel_;
  }
  const std::uint32_t latchedBits = monitor_.faultLatched() ? (status::kFaultLatched | status::kNotTrustworthy) : 0U;
  const bool timerTorn =
      capture_ != nullptr && timerTick != nullptr && (!timerTick->consistent || timerTick->tickSeq != tick.tickSeq);
  if (!tick.consistent || timerTorn) {
    // No new data this step; the next consistent tick covers the gap exactly (the latch holds
    // the counter value of its own tick), so nothing is lost, only delayed.
    tel_.tornSnapshots = tel_.tornSnapshots == UINT32_MAX ? UINT32_MAX : tel_.tornSnapshots + 1U;
    tel_.status = status::kTornSnapshot | latchedBits | sticky;
    return tel_;
  }
  if (!primed_) {
    if (tick.tickSeq == 0U) {
      // The latch's power-on value (TickLatch numbers its first tick 1): not a counter value
      // taken at a tick instant. Priming on it would count everything since power-on.
      tel_.status = status::kNoTickYet | status::kResync | latchedBits | sticky;
      return tel_;
    }
    lastSeq_ = tick.tickSeq;
    lastRaw_ = tick.counterRaw;
    primed_ = true;
    if (capture_ != nullptr && timerTick != nullptr) {
      capture_->prime(tick.counterRaw, timerTick->counterRaw);
    }
    tel_.sampleIndex = tick.tickSeq;
    tel_.status = status::kResync | latchedBits | sticky;
    return tel_;
  }
  const std::uint32_t span = tick.tickSeq - lastSeq_;  // wrapping: tick numbers wrap at 2^32
  if (span == 0U) {
    tel_.duplicateTicks = tel_.duplicateTicks == UINT32_MAX ? UINT32_MAX : tel_.duplicateTicks + 1U;
    tel_.status = status::kDuplicateTick | latchedBits | sticky;
    return tel_;
  }
  const std::uint32_t count = fx::wrappingDelta(tick.counterRaw, lastRaw_, cfg_.counterWidthBits);
  lastSeq_ = tick.tickSeq;
  lastRaw_ = tick.counterRaw;
  tel_.sampleIndex = tick.tickSeq;
  tel_.count = count;
  st |= status::kCountValid | sticky;

  if (span > 1U) {
    const std::uint32_t missed = span - 1U;
    tel_.overrunTicks = (UINT32_MAX - tel_.overrunTicks < missed) ? UINT32_MAX : tel_.overrunTicks + missed;
    st |= status::kOverrun;
  }
  if (span > k_.maxPeriodsPerSample) {
    // Too long a gap: the counter may have wrapped and the average is stale. Start again. The
    // count is reported for diagnosis but is not a sample (no kCountValid). A held reference
    // ages by the gap (it is time, not counts); the averages keep their last values.
    breakWindow(span);
    if (capture_ != nullptr) {
      // the capture timer may have wrapped meanwhile: restart the time chain at this tick
      if (timerTick != nullptr) {
        capture_->prime(tick.counterRaw, timerTick->counterRaw);
      } else {
        capture_->resync();
      }
    }
    tel_.periods = span > UINT16_MAX ? UINT16_MAX : static_cast<std::uint16_t>(span);
    tel_.speedRpmQ16 = 0;
    tel_.refCountQ16 = 0U;
    tel_.refUncertaintyQ16 = 0U;
    tel_.windowFill = 0U;
    tel_.bandLo = 0U;
    tel_.bandHi = UINT32_MAX;
    tel_.heldGapPeriods = heldGap_ > UINT16_MAX ? UINT16_MAX : static_cast<std::uint16_t>(heldGap_);
    tel_.status =
        (st & ~status::kCountValid) | status::kResync | latchedBits | (holding_ ? status::kHoldingReference : 0U);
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
  const Reference ref = useExternal ? external_ : ownReference();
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
  const bool flagged = v.low || v.high;
  st |= v.low ? status::kBandLow : 0U;
  st |= v.high ? status::kBandHigh : 0U;
  tel_.refCountQ16 = ref.xQ16;
  tel_.refUncertaintyQ16 = v.uncertaintyQ16;
  tel_.bandLo = v.bandLo;
  tel_.bandHi = v.bandHi;
  tel_.violationsLow = monitor_.violationsLow();
  tel_.violationsHigh = monitor_.violationsHigh();
  tel_.consecutiveViolations = monitor_.consecutive();
  tel_.maxConsecutiveViolations = monitor_.maxConsecutive();

  // A flagged count never enters the estimator that builds the monitor's reference (else the
  // reference walks to the faulty rate and the latch clears while the fault is still there).
  // An implausible count would corrupt the average for a whole window. Leaving either out is
  // not enough: the window would then hold two disjoint stretches of rotation, and both the
  // (1 + e)/p bound (one interval) and the drift allowance (lag = p) would understate the
  // reference's error. So the window restarts and the last clean reference is held.
  if (implausible || flagged) {
    breakWindow(periods);
    st |= status::kResync;
  } else {
    estimator_.update(count, periods);
    if (holding_) {
      heldGap_ = detail::saturatingAdd(heldGap_, periods, cfg::kMaxHoldPeriods);
      if (estimator_.reference().valid) {
        holding_ = false;  // the refilled window is clean: it is the reference from now on
        heldGap_ = 0U;
      }
    }
  }
  if (capture_ != nullptr) {
    if (timerTick != nullptr) {
      const bool brk = implausible || flagged;
      captureIn_ = CaptureSampleInput{tick.counterRaw,           count, periods, timerTick->counterRaw, rotation_,
                                      !brk && latchedBits == 0U, brk};
      captureDue_ = true;  // sampleWithCapture runs the capture stage after this
    } else {
      capture_->resync();  // no time for this tick: nothing to measure until primed again
      primed_ = false;
    }
  }
  // The configured estimator's output: the moving average and its claim here; the capture
  // stage replaces it with the capture estimate when it has one (kCaptureEstimate).
  // The window's mean (Q16, rounded down) is this estimate and the average telemetry below.
  const std::uint32_t p = estimator_.sumPeriods();
  const std::uint64_t meanQ16 = (p == 0U) ? 0U : fx::divU64(estimator_.sumCounts() << fx::kFracBits, p);
  if (p != 0U) {
    tel_.estCountQ16 = meanQ16;
    tel_.estUncertaintyQ16 = fx::divU64(std::uint64_t{fx::kOne} + k_.eQ16 + p - 1U, p) + 1U;
    tel_.remainingMisplacementQ16 = k_.eQ16;
  }
  tel_.estSpeedRpmQ16 = detail::rpmFromCountQ16(tel_.estCountQ16, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  tel_.windowFill = estimator_.fill();
  tel_.heldGapPeriods = heldGap_ > UINT16_MAX ? UINT16_MAX : static_cast<std::uint16_t>(heldGap_);
  st |= estimator_.full() ? status::kWindowFull : 0U;
  st |= (holding_ && !useExternal) ? status::kHoldingReference : 0U;

  const fx::RpmQ16 w = model::fixed::speedFromCountsQ16(count, periods, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
  if (w.raw == fx::kRpmQ16Max) {
    st |= status::kSpeedSaturated;
  }
  tel_.speedRpmQ16 = w.raw;
  if (p != 0U) {
    // an empty window (restart) keeps the last average; kAvgValid says whether it is this step's
    const fx::RpmQ16 wAvg =
        model::fixed::speedFromCountsQ16(estimator_.sumCounts(), p, cfg_.pulsesPerRev, cfg_.samplePeriodUs);
    st |= (wAvg.raw == fx::kRpmQ16Max) ? status::kSpeedSaturated : 0U;
    tel_.avgSpeedRpmQ16 = wAvg.raw;
    tel_.avgCountQ16 = meanQ16;
    st |= (estimator_.full() && !holding_) ? status::kAvgValid : 0U;
  }
  const bool latched = monitor_.faultLatched();
  st |= latched ? status::kFaultLatched : 0U;
  st |= (latched || flagged || implausible) ? status::kNotTrustworthy : 0U;
  if (!latched) {
    st |= monitor_.lastClear() == FaultClear::ByCommand ? status::kFaultClearedByCommand : 0U;
    st |= monitor_.lastClear() == FaultClear::BySamples ? status::kFaultClearedBySamples : 0U;
  }
  tel_.status = st;
  return tel_;
}

}  // namespace rwtacho::core
