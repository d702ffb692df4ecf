// The capture-timer estimators through the SpeedTask seam (capture_path.hpp): configuration
// selects them (and rejects them without a capture timer), the monitor's reference comes from
// their claim and never raises a false alarm, learning is gated on the monitor's verdict, and
// pulse-health flags reach telemetry with the pulse's index. Exact edge timelines computed here
// (capture_wheel.hpp: integer angles, edge times floored to the timer tick), not the simulator.
// RWTACHO_SWEEP_SCALE multiplies the random wheels (core_sweep, host).
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "capture_task.hpp"
#include "capture_wheel.hpp"
#include "rwtacho/core/capture_path.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/model/equations.hpp"
#include "static_rig.hpp"
#include "test_support.hpp"

#ifndef RWTACHO_SWEEP_SCALE
#define RWTACHO_SWEEP_SCALE 1
#endif

using rwtacho::core::CapturePath;
using rwtacho::core::CaptureTimer;
using rwtacho::core::ConfigError;
using rwtacho::core::EdgeRing;
using rwtacho::core::EstimatorKind;
using rwtacho::core::PulseFault;
using rwtacho::core::ReferenceSource;
using rwtacho::core::Rotation;
using rwtacho::core::SpeedEstimate;
using rwtacho::core::SpeedTask;
using rwtacho::core::TachoConfig;
using rwtacho::core::TachoTelemetry;
using rwtacho::core::TickSample;
using rwtacho::testing::EdgeSample;
using rwtacho::testing::Rng;
namespace status = rwtacho::core::status;

namespace {

using Wheel = rwtacho::testing::BasicCaptureWheel<2048U>;  // the claims' edges: W + 2 periods back
constexpr std::int64_t kRev = Wheel::kRev;

bool has(const TachoTelemetry& t, std::uint32_t bit) { return (t.status & bit) != 0U; }

/// rpm/1000 -> ndeg per period; rpm/s -> ndeg per period^2 (1 rpm = 6e9 ndeg/s).
std::int64_t rateOf(std::uint64_t milliRpm, std::uint32_t tsUs) {
  return static_cast<std::int64_t>(milliRpm * 6U * tsUs);
}
std::int64_t accelOf(std::uint64_t rpmPerSec, std::uint32_t tsUs) {
  return static_cast<std::int64_t>(rpmPerSec * 6U * std::uint64_t{tsUs} * tsUs / 1'000U);
}

TachoConfig captureConfig(EstimatorKind kind, std::uint32_t pulses, std::uint32_t tsUs, std::uint16_t window,
                          std::uint32_t thetaMdeg, std::uint32_t maxAccel) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.pulsesPerRev = pulses;
  c.samplePeriodUs = tsUs;
  c.windowSamples = window;
  c.thetaEMilliDeg = thetaMdeg;
  c.maxAccelRpmPerSec = maxAccel;
  c.estimator = kind;
  return c;
}

/// A SpeedTask with a capture path (capture_task.hpp), driven by an exact wheel: each step turns
/// the wheel one period, queues its edges in the ring as the edge ISR would, and steps the task
/// with the tick's counter and timer values.
struct Rig : rwtacho::testing::CaptureTask {
  Wheel wheel;
  EdgeSample s{};
  std::int64_t phiAt[512] = {};
  std::int64_t periodTicks;
  std::uint32_t pulses;

  Rig(const TachoConfig& c, const std::int64_t* offsets, std::int64_t startNdeg)
      : CaptureTask(CaptureTimer{1'000'000U, 32U}),
        wheel(c.pulsesPerRev, offsets, static_cast<std::int64_t>(c.samplePeriodUs), 32U, startNdeg),
        periodTicks(static_cast<std::int64_t>(c.samplePeriodUs)),
        pulses(c.pulsesPerRev) {
    phiAt[0] = wheel.phi();
    start(c, wheel.edgeTotal(), wheel.tickRaw());  // prime on the first tick, at wheel time 0
  }
  const TachoTelemetry& step() {
    wheel.turn(s);
    push(s);
    phiAt[tick & 511U] = wheel.phi();  // the tick this sample ends
    return sample(wheel.edgeTotal(), s.tickRaw);
  }
  /// The task misses `n` ticks (more than maxPeriodsPerSample: it resyncs on the next step) while
  /// the wheel stands still, e.g. to be replaced.
  void standStill(std::uint32_t n) {
    const std::int64_t rate = wheel.rate();
    wheel.setRate(0);
    for (std::uint32_t i = 0U; i < n; ++i) {
      wheel.turn(s);
      ++tick;
      phiAt[(tick - 1U) & 511U] = wheel.phi();
    }
    wheel.setRate(rate);
  }
  /// The capture estimate's claim holds over the span it is about (two captured edges, or two
  /// ticks: the moving average's window).
  bool claimHolds(const SpeedEstimate& e) const {
    if (rwtacho::testing::holdsOverEdges(wheel, e, pulses, static_cast<double>(periodTicks))) {
      return true;
    }
    const auto from = static_cast<std::int64_t>(e.fromTicks);
    const auto to = static_cast<std::int64_t>(e.toTicks);
    if (from % periodTicks != 0 || to % periodTicks != 0 || to <= from || (to - from) / periodTicks > 256) {
      return false;
    }
    const auto n0 = static_cast<std::uint32_t>(from / periodTicks);
    const auto n1 = static_cast<std::uint32_t>(to / periodTicks);
    const std::uint64_t t = rwtacho::testing::trueMeanQ16(phiAt[n1 & 511U] - phiAt[n0 & 511U], pulses, n1 - n0);
    const std::uint64_t err = e.xQ16 > t ? e.xQ16 - t : t - e.xQ16;
    return err < e.uQ16 + 1U;
  }
};

Rig& freshRig(const TachoConfig& c, const std::int64_t* offsets, std::int64_t start) {
  return rwtacho::testing::freshRig<Rig>(c, offsets, start);
}

const EstimatorKind kCaptureKinds[] = {EstimatorKind::Calibrated, EstimatorKind::TMethod, EstimatorKind::MtMethod};

}  // namespace

TEST_GROUP(SpeedTaskCapture){};

// A capture estimator without a capture timer is a bad configuration like any other: rejected
// with kConfigRejected, the running configuration stays in force. With one, each kind runs.
TEST(SpeedTaskCapture, EstimatorSelectedByConfigurationAndRejectedWithoutCaptureTimer) {
  {
    SpeedTask<>& task = rwtacho::testing::freshRig<SpeedTask<>>();
    CHECK_TRUE(task.configure(rwtacho::core::defaultConfig()) == ConfigError::Ok);
    for (const EstimatorKind k : kCaptureKinds) {
      TachoConfig c = rwtacho::core::defaultConfig();
      c.estimator = k;
      CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::Ok);  // valid as such: the platform lacks the timer
      CHECK_TRUE(task.configure(c) == ConfigError::NoCaptureTimer);
      CHECK_TRUE(has(task.telemetry(), status::kConfigRejected));
      CHECK_TRUE(task.config().estimator == EstimatorKind::MovingAverage);  // the previous one runs
      CHECK_TRUE(task.capture() == nullptr);
    }
  }
  std::int64_t offsets[18] = {};
  Rig& r = freshRig(captureConfig(EstimatorKind::MovingAverage, 18U, 100'000U, 4U, 1'000U, 100U), offsets, 0);
  CHECK_TRUE(r.configured == ConfigError::Ok);
  CHECK_TRUE(r.task.capture() == nullptr);  // the moving average needs no capture timer
  for (const EstimatorKind k : kCaptureKinds) {
    CHECK_TRUE(r.task.configure(captureConfig(k, 18U, 100'000U, 4U, 1'000U, 100U)) == ConfigError::Ok);
    CHECK_TRUE(r.task.capture() == &r.path);
    UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(k), r.task.telemetry().estimatorKind);
  }
  // theta_e of half a spacing (e = 1) is beyond what the capture estimators take
  CHECK_TRUE(r.task.configure(captureConfig(EstimatorKind::Calibrated, 18U, 100'000U, 4U, 10'000U, 100U)) ==
             ConfigError::CaptureThetaEOutOfRange);
  CHECK_TRUE(r.task.config().estimator == EstimatorKind::MtMethod);
  TachoConfig bad = rwtacho::core::defaultConfig();
  bad.estimator = static_cast<EstimatorKind>(7);
  CHECK_TRUE(rwtacho::core::validate(bad) == ConfigError::EstimatorOutOfRange);
}

namespace {
struct NarrowTimer {
  EdgeRing<> ring;
  CapturePath path{ring, CaptureTimer{1'000'000U, 16U}};
  SpeedTask<> task;
};
}  // namespace

// A 16-bit timer at 1 MHz wraps within Ts = 0.1 s: the capture estimators cannot time a period.
TEST(SpeedTaskCapture, CaptureTimerThatWrapsWithinAPeriodIsRejected) {
  NarrowTimer& n = rwtacho::testing::freshRig<NarrowTimer>();
  n.task.attachCapture(&n.path);
  CHECK_TRUE(n.task.configure(captureConfig(EstimatorKind::Calibrated, 18U, 100'000U, 4U, 1'000U, 100U)) ==
             ConfigError::CaptureTimerOutOfRange);
  CHECK_TRUE(has(n.task.telemetry(), status::kConfigRejected));
  CHECK_TRUE(has(n.task.telemetry(), status::kNotConfigured));
  // at Ts = 50 ms it fits (50 000 ticks < 65 536)
  CHECK_TRUE(n.task.configure(captureConfig(EstimatorKind::Calibrated, 18U, 50'000U, 4U, 1'000U, 100U)) ==
             ConfigError::Ok);
}

// Convergence through the task: within 10 revolutions every pulse is learned, the estimate is
// within the ideal-tacho bound 1/W and far inside it, the misplacement left is below e, and the
// monitor's band is narrower than the moving average's on the same wheel.
TEST(SpeedTaskCapture, ConvergesAndTightensTheMonitorsBand) {
  Rng rng(0x5EED11ULL);
  std::int64_t offsets[18];
  rwtacho::testing::randomOffsets(rng, 18U, 1'000U, offsets);
  const std::uint32_t samplesPerRev = 10U;  // 60 rpm at Ts 0.1 s: 1.8 pulses per sample
  std::uint64_t maU = 0U;
  {
    Rig& r = freshRig(captureConfig(EstimatorKind::MovingAverage, 18U, 100'000U, 4U, 1'000U, 100U), offsets, 7);
    r.wheel.setRate(rateOf(60'000U, 100'000U));
    for (std::uint32_t n = 0U; n < 12U * samplesPerRev; ++n) {
      r.step();
    }
    maU = r.task.telemetry().refUncertaintyQ16;
  }
  Rig& r = freshRig(captureConfig(EstimatorKind::Calibrated, 18U, 100'000U, 4U, 1'000U, 100U), offsets, 7);
  r.wheel.setRate(rateOf(60'000U, 100'000U));
  std::uint32_t learnedAt = 0U;
  for (std::uint32_t n = 0U; n < 12U * samplesPerRev; ++n) {
    const TachoTelemetry& t = r.step();
    CHECK_FALSE(has(t, status::kBandLow) || has(t, status::kBandHigh) || has(t, status::kFaultLatched));
    CHECK_FALSE(has(t, status::kPulseMissing) || has(t, status::kPulseSpurious));
    if (has(t, status::kCaptureEstimate)) {
      CHECK_TRUE(r.claimHolds(r.path.estimate()));
    }
    if (learnedAt == 0U && has(t, status::kPatternLearned)) {
      learnedAt = n + 1U;
    }
  }
  CHECK_TRUE(learnedAt != 0U && learnedAt <= 10U * samplesPerRev);
  const TachoTelemetry& t = r.task.telemetry();
  CHECK_TRUE(has(t, status::kCaptureEstimate));
  const std::uint64_t e = rwtacho::model::fixed::misplacementQ16(1'000U, 18U);
  CHECK_TRUE(t.remainingMisplacementQ16 < e / 4U);
  CHECK_TRUE(t.estUncertaintyQ16 < 65'536U / 4U / 10U);  // a tenth of the ideal bound 1/W
  CHECK_TRUE(t.refUncertaintyQ16 < maU);
  CHECK_TRUE(has(t, status::kBandChecked));
}

// Random wheels anywhere the capture estimators accept (P 8..64, Ts 0.1/0.125 s, W 1..32,
// theta_e below 180/P, 2..2000 rpm, ramps within the configured acceleration, any phase), each
// capture kind: every capture estimate is within its claim, the monitor never flags a count and
// pulse health never flags a healthy wheel.
TEST(SpeedTaskCapture, NoSampleOutsideTheClaimAndNoFalseAlarm) {
  Rng rng(0xCA97A5ULL);
  std::uint32_t estimates = 0U;
  std::uint32_t checked = 0U;
  for (std::uint32_t wheelNo = 0U; wheelNo < 12U * RWTACHO_SWEEP_SCALE; ++wheelNo) {
    const auto pulses = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
    const std::uint32_t tsUs = rng.chance(50U) ? 100'000U : 125'000U;
    const std::uint32_t maxTheta = 180'000U / pulses < 1'500U ? 180'000U / pulses : 1'500U;
    const auto theta = static_cast<std::uint32_t>(rng.uniform(0U, maxTheta - 1U));
    std::int64_t offsets[64];
    rwtacho::testing::randomOffsets(rng, pulses, theta, offsets);
    const auto w = static_cast<std::uint16_t>(rng.uniform(1U, 32U));
    const EstimatorKind kind = kCaptureKinds[rng.uniform(0U, 2U)];
    const auto maxAccel = static_cast<std::uint32_t>(rng.uniform(10U, 200U));
    // at least one pulse per sample (below it the count monitor has little to check)
    const std::uint64_t minMrpm = 60'000'000'000ULL / (std::uint64_t{pulses} * tsUs) + 1U;
    // at most 2000 rpm, and the rig remembers the window's edges: (W + 2) periods within 2048 edges
    const std::uint64_t fitMrpm = 2'000U * 60'000'000'000ULL / (std::uint64_t{w + 2U} * pulses * tsUs);
    const std::uint64_t mrpm = rng.uniform(minMrpm, fitMrpm < 2'000'000U ? fitMrpm : 2'000'000U);
    Rig& r = freshRig(captureConfig(kind, pulses, tsUs, w, theta, maxAccel), offsets, rng.uniformSigned(0, kRev - 1));
    CHECK_TRUE(r.configured == ConfigError::Ok);
    r.wheel.setRate(rateOf(mrpm, tsUs));
    const bool ramp = rng.chance(40U);
    const std::uint32_t samples = 200U;
    for (std::uint32_t n = 0U; n < samples; ++n) {
      if (ramp && n == 100U) {
        // a ramp at 90 % of the configured acceleration, down while fast enough
        const std::int64_t a = accelOf(maxAccel * 9U / 10U, tsUs);
        r.wheel.setAccel(mrpm > 2U * minMrpm ? -(a & ~std::int64_t{1}) : (a & ~std::int64_t{1}));
      }
      if (ramp && r.wheel.rate() - accelOf(maxAccel, tsUs) < 2 * rateOf(minMrpm, tsUs)) {
        r.wheel.setAccel(0);  // stay above one pulse per sample (a slower wheel is not checked)
      }
      const TachoTelemetry& t = r.step();
      CHECK_FALSE(has(t, status::kBandLow) || has(t, status::kBandHigh));
      CHECK_FALSE(has(t, status::kFaultLatched));
      CHECK_FALSE(has(t, status::kPulseMissing) || has(t, status::kPulseSpurious));
      checked += has(t, status::kBandChecked) ? 1U : 0U;
      if (has(t, status::kCaptureEstimate)) {
        ++estimates;
        CHECK_TRUE(r.claimHolds(r.path.estimate()));
        UNSIGNED_LONGS_EQUAL(r.path.estimate().xQ16, t.estCountQ16);
        UNSIGNED_LONGS_EQUAL(r.path.estimate().uQ16, t.estUncertaintyQ16);
      }
    }
    UNSIGNED_LONGS_EQUAL(0U, r.task.telemetry().missingPulses);
    UNSIGNED_LONGS_EQUAL(0U, r.task.telemetry().spuriousEdges);
  }
  CHECK_TRUE(estimates > 12U * RWTACHO_SWEEP_SCALE * 100U);
  CHECK_TRUE(checked > 12U * RWTACHO_SWEEP_SCALE * 100U);
}

// Direction reversal at a tick (the task is told the new direction): no false alarm, every
// claim holds in both directions, and the learned pattern survives (the numbering follows the
// wheel back), so the estimate is tight again right after the reversal.
TEST(SpeedTaskCapture, SpeedReversalKeepsThePatternAndTheClaims) {
  Rng rng(0x4E7E45EULL);
  std::int64_t offsets[24];
  rwtacho::testing::randomOffsets(rng, 24U, 1'000U, offsets);
  Rig& r = freshRig(captureConfig(EstimatorKind::Calibrated, 24U, 100'000U, 4U, 1'000U, 100U), offsets, 123'456'789);
  r.wheel.setRate(rateOf(90'000U, 100'000U));
  for (std::uint32_t n = 0U; n < 120U; ++n) {
    r.step();
  }
  CHECK_TRUE(has(r.task.telemetry(), status::kPatternLearned));
  for (std::uint32_t leg = 0U; leg < 3U; ++leg) {
    r.task.setRotation(leg % 2U == 0U ? Rotation::Reverse : Rotation::Forward);
    r.wheel.setRate(-r.wheel.rate());
    for (std::uint32_t n = 0U; n < 40U; ++n) {
      const TachoTelemetry& t = r.step();
      CHECK_FALSE(has(t, status::kBandLow) || has(t, status::kBandHigh) || has(t, status::kFaultLatched));
      CHECK_FALSE(has(t, status::kPulseMissing) || has(t, status::kPulseSpurious));
      if (has(t, status::kCaptureEstimate)) {
        CHECK_TRUE(r.claimHolds(r.path.estimate()));
      }
      if (n >= 10U) {
        CHECK_TRUE(has(t, status::kCaptureEstimate));
        CHECK_TRUE(t.remainingMisplacementQ16 < rwtacho::model::fixed::misplacementQ16(1'000U, 24U) / 4U);
      }
    }
  }
  CHECK_TRUE(has(r.task.telemetry(), status::kPatternLearned));
}

// A replaced wheel (a new misplacement pattern, still within theta_e), swapped while the wheel
// stood still and the task was not stepped (it resyncs, keeping the pulse numbering and the old
// pattern): the claim holds on every sample while it relearns (no sample outside it, no false
// alarm), the disagreeing pulses are relearned, and it converges to the new pattern.
TEST(SpeedTaskCapture, ReplacedWheelIsRelearnedWithoutASampleOutsideTheClaim) {
  Rng rng(0x4E91ACEULL);
  std::int64_t a[18];
  std::int64_t b[18];
  rwtacho::testing::randomOffsets(rng, 18U, 1'000U, a);
  rwtacho::testing::randomOffsets(rng, 18U, 1'000U, b);
  Rig& r = freshRig(captureConfig(EstimatorKind::Calibrated, 18U, 100'000U, 4U, 1'000U, 100U), a, 0);
  r.wheel.setRate(rateOf(150'000U, 100'000U));  // 4 samples per revolution
  for (std::uint32_t n = 0U; n < 60U; ++n) {
    r.step();
  }
  CHECK_TRUE(has(r.task.telemetry(), status::kPatternLearned));
  const std::uint32_t restartsBefore = r.path.calibrated().positions().restarts();
  r.standStill(20U);
  r.wheel.setOffsets(b);
  bool relearned = false;
  for (std::uint32_t n = 0U; n < 80U; ++n) {
    const TachoTelemetry& t = r.step();
    CHECK_FALSE(has(t, status::kBandLow) || has(t, status::kBandHigh) || has(t, status::kFaultLatched));
    CHECK_FALSE(has(t, status::kPulseMissing) || has(t, status::kPulseSpurious));
    if (has(t, status::kCaptureEstimate)) {
      CHECK_TRUE(r.claimHolds(r.path.estimate()));
    }
    relearned = relearned || (n > 8U && has(t, status::kPatternLearned));
  }
  CHECK_TRUE(r.path.calibrated().positions().restarts() + r.path.health().movedPulses > restartsBefore);
  CHECK_TRUE(relearned);
  CHECK_TRUE(r.task.telemetry().remainingMisplacementQ16 < rwtacho::model::fixed::misplacementQ16(1'000U, 18U) / 4U);
}

// The monitor gates learning: with an external reference far from the wheel every count is
// flagged, and nothing is ever learned; the same wheel with the right reference learns.
TEST(SpeedTaskCapture, FlaggedCountsNeverTrainThePattern) {
  Rng rng(0x6A7EULL);
  std::int64_t offsets[18];
  rwtacho::testing::randomOffsets(rng, 18U, 1'000U, offsets);
  for (std::uint32_t right = 0U; right < 2U; ++right) {
    TachoConfig c = captureConfig(EstimatorKind::Calibrated, 18U, 100'000U, 4U, 1'000U, 100U);
    c.referenceSource = ReferenceSource::External;
    Rig& r = freshRig(c, offsets, 99);
    r.task.setExternalReference(rwtacho::fx::RpmQ16{(right != 0U ? 300 : 900) * 65'536},
                                rwtacho::fx::RpmQ16{5 * 65'536});
    r.wheel.setRate(rateOf(300'000U, 100'000U));
    std::uint32_t flagged = 0U;
    for (std::uint32_t n = 0U; n < 100U; ++n) {
      const TachoTelemetry& t = r.step();
      flagged += (has(t, status::kBandLow) || has(t, status::kBandHigh)) ? 1U : 0U;
    }
    if (right != 0U) {
      UNSIGNED_LONGS_EQUAL(0U, flagged);
      CHECK_TRUE(r.path.calibrated().positions().allConverged());
    } else {
      UNSIGNED_LONGS_EQUAL(100U, flagged);
      UNSIGNED_LONGS_EQUAL(0U, r.path.calibrated().positions().convergedPulses());
    }
  }
}

// A dead pulse and a doubled pulse after convergence: flagged in telemetry within two
// revolutions, with the pulse's index, counted, and never trained into the pattern.
TEST(SpeedTaskCapture, DeadAndDoubledPulsesReachTelemetryWithTheirIndex) {
  Rng rng(0xDEADULL);
  std::int64_t offsets[30];
  rwtacho::testing::randomOffsets(rng, 30U, 1'000U, offsets);
  for (std::uint32_t kindNo = 0U; kindNo < 2U; ++kindNo) {
    const bool dead = kindNo == 0U;
    Rig& r = freshRig(captureConfig(EstimatorKind::Calibrated, 30U, 100'000U, 4U, 1'000U, 100U), offsets, 0);
    r.wheel.setRate(rateOf(200'000U, 100'000U));  // 3 samples per revolution, 10 pulses per sample
    for (std::uint32_t n = 0U; n < 40U; ++n) {
      r.step();
    }
    CHECK_TRUE(has(r.task.telemetry(), status::kPatternLearned));
    const std::int32_t bad = 17;
    // pulse indices count from the first edge the task saw (an index pulse would name them
    // absolutely): from angle 0, that is pulse 0 if it lies above 0, else pulse 1
    const auto expected = static_cast<unsigned>(offsets[0] > 0 ? bad : bad - 1);
    if (dead) {
      r.wheel.setDeadPulse(bad);
    } else {
      r.wheel.setDoubledPulse(bad, 300);  // 0.3 ms after the real edge
    }
    std::uint32_t flaggedAt = 0U;
    for (std::uint32_t n = 0U; n < 6U && flaggedAt == 0U; ++n) {  // two revolutions
      const TachoTelemetry& t = r.step();
      if (has(t, dead ? status::kPulseMissing : status::kPulseSpurious)) {
        flaggedAt = n + 1U;
        UNSIGNED_LONGS_EQUAL(expected, t.pulseFaultIndex);
        UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(dead ? PulseFault::Missing : PulseFault::Spurious),
                             t.pulseFaultKind);
        UNSIGNED_LONGS_EQUAL(1U, dead ? t.missingPulses : t.spuriousEdges);
      }
    }
    CHECK_TRUE(flaggedAt != 0U);
    // it stays flagged every revolution, always with the same index
    for (std::uint32_t n = 0U; n < 30U; ++n) {
      const TachoTelemetry& t = r.step();
      if (has(t, dead ? status::kPulseMissing : status::kPulseSpurious)) {
        UNSIGNED_LONGS_EQUAL(expected, t.pulseFaultIndex);
      }
    }
    CHECK_TRUE((dead ? r.task.telemetry().missingPulses : r.task.telemetry().spuriousEdges) >= 10U);
  }
}

// Low speed, high acceleration bound (200 rpm/s): one interval against the previous one cannot
// tell a dead pulse from a slow-down the bound allows (at 35 rpm, P 24 the one-sided check took
// 2.67 revolutions and named the wrong pulse); judged against both neighbours it is caught
// within two revolutions with its index. And a healthy wheel zig-zagging at 95 % of the bound
// at the same speeds is never flagged.
TEST(SpeedTaskCapture, DeadPulseAtLowSpeedJudgedAgainstBothNeighbours) {
  struct Speed {
    std::uint32_t pulses;
    std::uint64_t mrpm;
  };
  const Speed speeds[] = {{24U, 35'000U}, {24U, 40'000U}, {18U, 40'000U}, {30U, 35'000U}};
  Rng rng(0x10755EEDULL);
  for (const Speed& sp : speeds) {
    std::int64_t offsets[30];
    rwtacho::testing::randomOffsets(rng, sp.pulses, 1'000U, offsets);
    const std::uint32_t samplesPerRev = static_cast<std::uint32_t>(600'000U / sp.mrpm) + 1U;  // 60 s/rpm / Ts
    {
      Rig& r = freshRig(captureConfig(EstimatorKind::Calibrated, sp.pulses, 100'000U, 4U, 1'000U, 200U), offsets,
                        kRev / sp.pulses / 2);  // first edge: pulse 1
      r.wheel.setRate(rateOf(sp.mrpm, 100'000U));
      for (std::uint32_t n = 0U; n < 12U * samplesPerRev; ++n) {
        r.step();
      }
      CHECK_TRUE(has(r.task.telemetry(), status::kPatternLearned));
      const std::int32_t bad = static_cast<std::int32_t>(sp.pulses / 3U);
      r.wheel.setDeadPulse(bad);
      const std::uint32_t seq0 = r.wheel.edgeTotal();
      bool flagged = false;
      for (std::uint32_t n = 0U; n < 2U * samplesPerRev + 1U && !flagged; ++n) {
        const TachoTelemetry& t = r.step();
        flagged = has(t, status::kPulseMissing);
      }
      CHECK_TRUE(flagged);
      const TachoTelemetry& t = r.task.telemetry();
      UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(bad - 1), t.pulseFaultIndex);  // pulse 1 is index 0
      CHECK_TRUE(t.pulseFaultEdge - seq0 <= 2U * sp.pulses);                    // within two revolutions
    }
    {
      Rig& r = freshRig(captureConfig(EstimatorKind::Calibrated, sp.pulses, 100'000U, 4U, 1'000U, 200U), offsets, 0);
      r.wheel.setRate(rateOf(sp.mrpm + 10'000U, 100'000U));
      const std::int64_t a = accelOf(190U, 100'000U) & ~std::int64_t{1};
      for (std::uint32_t n = 0U; n < 20U * samplesPerRev; ++n) {
        r.wheel.setAccel(n % 2U == 0U ? -a : a);
        const TachoTelemetry& t = r.step();
        CHECK_FALSE(has(t, status::kPulseMissing) || has(t, status::kPulseSpurious));
        CHECK_FALSE(has(t, status::kBandLow) || has(t, status::kBandHigh));
        if (has(t, status::kCaptureEstimate)) {
          CHECK_TRUE(r.claimHolds(r.path.estimate()));
        }
      }
    }
  }
}
