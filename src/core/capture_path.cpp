// Capture-timer estimators behind SpeedTask (include/rwtacho/core/capture_path.hpp).
#include "rwtacho/core/capture_path.hpp"

#include "rwtacho/core/t_method.hpp"
#include "rwtacho/model/fixed_point.hpp"

namespace rwtacho::core {

namespace {
CalibratedConfig calibratedConfig(CaptureTimer timer, std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs,
                                  std::uint16_t windowSamples, std::uint64_t eQ16, std::uint64_t accelQ16) {
  return CalibratedConfig{pulsesPerRev,
                          samplePeriodUs,
                          timer.hz,
                          timer.bits,
                          windowSamples,
                          eQ16,
                          accelQ16,
                          calcfg::kPatternTolQ16,
                          calcfg::kHealthMarginQ16,
                          calcfg::kLearnedMarginQ16};
}
}  // namespace

CaptureCheck CapturePath::check(EstimatorKind kind, std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs,
                                std::uint16_t windowSamples, std::uint64_t eQ16) const {
  static_cast<void>(kind);  // every capture kind runs on the calibrated estimator's edge track
  const CalibratedConfigError err =
      validate(calibratedConfig(timer_, pulsesPerRev, samplePeriodUs, windowSamples, eQ16, 0U));
  if (err == CalibratedConfigError::Timer) {
    return CaptureCheck::TimerOutOfRange;
  }
  if (err == CalibratedConfigError::ThetaE) {
    return CaptureCheck::ThetaEOutOfRange;
  }
  // P, Ts and W are the task's own ranges, already checked by validate(TachoConfig)
  return CaptureCheck::Ok;
}

void CapturePath::configure(EstimatorKind kind, std::uint32_t pulsesPerRev, std::uint32_t samplePeriodUs,
                            std::uint16_t windowSamples, std::uint64_t eQ16, std::uint64_t accelQ16,
                            std::uint8_t counterWidthBits) {
  kind_ = kind;
  pulsesPerRev_ = pulsesPerRev;
  eQ16_ = eQ16;
  counterMask_ = counterWidthBits >= 32U ? 0xFFFFFFFFU : ((1U << counterWidthBits) - 1U);
  period_ = PeriodTicks{std::uint64_t{samplePeriodUs} * timer_.hz};
  static_cast<void>(
      cal_.configure(calibratedConfig(timer_, pulsesPerRev, samplePeriodUs, windowSamples, eQ16, accelQ16)));
  est_ = kNoEstimate;
  ref_ = Reference{false, 0U, 0U, 0U, 0U, 0U};
}

void CapturePath::drain() {
  for (std::uint32_t i = 0U; i < calcfg::kEdgeRingCapacity; ++i) {
    CapturedEdge e{0U, 0U};
    if (!ring_->peek(e)) {
      break;
    }
    ring_->pop();
  }
}

void CapturePath::prime(std::uint32_t counterRaw, std::uint32_t tickTimerRaw) {
  // Edges queued before this tick may be older than a timer wrap: not timed. The edge track
  // numbers the next edge from its sequence number (the gap counts as dropped timestamps).
  drain();
  lastRaw_ = counterRaw;
  cal_.restart();
  cal_.suspectPattern();  // the wheel went unseen: it may have been replaced
  cal_.prime(tickTimerRaw);
  est_ = kNoEstimate;
  ref_ = Reference{false, 0U, 0U, 0U, 0U, 0U};
}

void CapturePath::resync() {
  cal_.restart();
  cal_.suspectPattern();
  est_ = kNoEstimate;
  ref_ = Reference{false, 0U, 0U, 0U, 0U, 0U};
}

std::uint32_t CapturePath::feedEdges(std::uint32_t counterRaw) {
  // This sample's edges are numbered lastRaw_ + 1 .. counterRaw (modulo the counter width).
  // Later edges (queued after the tick, before the task ran) stay for the next sample.
  const std::uint32_t count = (counterRaw - lastRaw_) & counterMask_;
  std::uint32_t fed = 0U;
  for (std::uint32_t i = 0U; i < calcfg::kEdgeRingCapacity; ++i) {
    CapturedEdge e{0U, 0U};
    if (!ring_->peek(e)) {
      break;
    }
    const std::uint32_t after = (e.seq - lastRaw_) & counterMask_;
    if (after == 0U || after > count) {
      break;
    }
    ring_->pop();
    cal_.onEdge(e);
    ++fed;
  }
  lastRaw_ = counterRaw;
  return fed;
}

void CapturePath::sample(const CaptureSampleInput& in) {
  cal_.beginSample(in.direction, in.trainable);
  if (in.restart) {
    // The window must stay one stretch of clean rotation: start again at this tick. The edges
    // still number the pulses and are checked by pulse health (its chain goes on), but train
    // nothing.
    static_cast<void>(feedEdges(in.counterRaw));
    cal_.discardSample(in.tickTimerRaw);
    est_ = kNoEstimate;
    ref_ = Reference{false, 0U, 0U, 0U, 0U, 0U};
    return;
  }
  static_cast<void>(feedEdges(in.counterRaw));
  cal_.endSample(in.count, in.periods, in.tickTimerRaw);
  switch (kind_) {
    case EstimatorKind::TMethod: est_ = tEstimate(cal_.track(), pulsesPerRev_, period_); break;
    case EstimatorKind::MtMethod: est_ = cal_.plainMt(); break;
    case EstimatorKind::Calibrated:
    case EstimatorKind::MovingAverage: est_ = cal_.estimate(); break;
  }
  ref_ = cal_.referenceOf(est_);
}

}  // namespace rwtacho::core
