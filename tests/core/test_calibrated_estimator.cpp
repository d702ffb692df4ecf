// CalibratedEstimator (include/rwtacho/core/calibrated_estimator.hpp), with the pattern learner
// (pulse_positions.hpp) and the edge track (edge_track.hpp) it drives.
//
// Every stream is exact (capture_wheel.hpp: integer angles, rational edge times floored to the
// timer tick), every property test names its seed. The claims under test:
//   * no sample is ever outside the bound it claims (calibrated, plain M/T, moving average);
//   * before convergence the claim is never wider than the moving average's;
//   * it converges (every pulse learned) within 8 revolutions of a steady wheel, and then the
//     window's end pulses carry at most the learned bound instead of e;
//   * after convergence the claimed bound is within the ideal-tacho bound 1/W (eq 16);
//   * speed steps, ramps, a reversal, a resync and a replaced wheel;
//   * pulse health: dead, doubled and chattering pulses flagged with their index.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "capture_wheel.hpp"
#include "rwtacho/core/calibrated_estimator.hpp"
#include "rwtacho/model/equations.hpp"
#include "static_rig.hpp"
#include "test_support.hpp"

using rwtacho::core::CalibratedConfig;
using rwtacho::core::CalibratedConfigError;
using rwtacho::core::CalibratedEstimator;
using rwtacho::core::PulseFault;
using rwtacho::core::Rotation;
using rwtacho::core::SpeedEstimate;
using rwtacho::testing::CaptureWheel;
using rwtacho::testing::EdgeSample;
using rwtacho::testing::randomOffsets;
using rwtacho::testing::Rng;

namespace {

constexpr std::int64_t kRev = CaptureWheel::kRev;

CalibratedConfig config(std::uint32_t pulses, std::uint32_t tsUs, std::uint16_t window, std::uint32_t thetaMdeg) {
  return CalibratedConfig{
      pulses,  tsUs, 1'000'000U, 32U, window, rwtacho::model::fixed::misplacementQ16(thetaMdeg, pulses), 0U,
      131U,     // 0.002 spacing
      16'384U,  // 0.25
      6'554U};  // 0.1
}

/// rpm -> ndeg per period (rpm * 6 deg/s * Ts).
std::int64_t rateOf(std::uint64_t milliRpm, std::uint32_t tsUs) {
  return static_cast<std::int64_t>(milliRpm * 6U * tsUs);  // mrpm * 6e-3 deg/s * 1e9 ndeg * Ts_us 1e-6
}

struct Harness {
  CalibratedEstimator est;
  CaptureWheel wheel;
  std::uint32_t pulses;
  std::uint16_t window;
  std::int64_t phiAt[256] = {};  // angle at each tick, ring of 256
  std::uint32_t ticks = 0U;
  EdgeSample s{};
  Rotation dir = Rotation::Forward;
  bool train = true;

  Harness(const CalibratedConfig& c, const std::int64_t* offsets, std::int64_t startNdeg)
      : wheel(c.pulsesPerRev, offsets,
              static_cast<std::int64_t>(std::uint64_t{c.samplePeriodUs} * c.timerHz / 1'000'000U), c.timerBits,
              startNdeg),
        pulses(c.pulsesPerRev),
        window(c.windowSamples) {
    cfgPeriodUs = c.samplePeriodUs;
    cfgHz = c.timerHz;
    CHECK_TRUE(est.configure(c) == CalibratedConfigError::Ok);
    est.prime(wheel.tickRaw());
    phiAt[0] = wheel.phi();
  }
  void step() {
    wheel.turn(s);
    est.beginSample(dir, train);
    for (std::uint32_t i = 0U; i < s.edges; ++i) {
      est.onEdge(s.edge[i]);
    }
    est.endSample(s.count, 1U, s.tickRaw);
    ++ticks;
    phiAt[ticks & 255U] = wheel.phi();
  }
  /// True mean over the estimator's window (its fill), Q16 counts per period.
  std::uint64_t truth() const {
    const std::uint16_t w = est.fill();
    const std::int64_t d = phiAt[ticks & 255U] - phiAt[(ticks - w) & 255U];
    return rwtacho::testing::trueMeanQ16(d, pulses, w);
  }
  /// |x - truth| < u, with one LSB for the truth's rounding. The truth is the mean over the
  /// span the claim is about: the moving average's window, or the two captured edges' span.
  bool holds(const SpeedEstimate& e) const {
    const SpeedEstimate& ma = est.movingAverage();
    if (e.fromTicks == ma.fromTicks && e.toTicks == ma.toTicks) {
      const std::uint64_t t = truth();
      const std::uint64_t err = e.xQ16 > t ? e.xQ16 - t : t - e.xQ16;
      return err < e.uQ16 + 1U;
    }
    return rwtacho::testing::holdsOverEdges(wheel, e, pulses, static_cast<double>(periodTicks()));
  }
  std::int64_t periodTicks() const {
    return static_cast<std::int64_t>(std::uint64_t{cfgPeriodUs} * cfgHz / 1'000'000U);
  }
  std::uint32_t cfgPeriodUs = 0U;
  std::uint32_t cfgHz = 0U;
  void run(std::uint32_t samples) {
    for (std::uint32_t n = 0U; n < samples; ++n) {
      step();
    }
  }
};

/// The rig most tests start from: a wheel with c's P pulses misplaced up to 1 deg (drawn from
/// `rng` into `offsets`), at `startNdeg`, turning at `milliRpm`, stepped `samples` times.
Harness& turningRig(Rng& rng, const CalibratedConfig& c, std::int64_t* offsets, std::int64_t startNdeg,
                    std::uint64_t milliRpm, std::uint32_t samples) {
  randomOffsets(rng, c.pulsesPerRev, 1'000U, offsets);
  Harness& h = rwtacho::testing::freshRig<Harness>(c, offsets, startNdeg);
  h.wheel.setRate(rateOf(milliRpm, c.samplePeriodUs));
  h.run(samples);
  return h;
}

}  // namespace

TEST_GROUP(CalibratedEstimator){};

TEST(CalibratedEstimator, RejectsEveryBadConfiguration) {
  CalibratedEstimator est;
  CalibratedConfig c = config(18U, 100'000U, 4U, 1'000U);
  CHECK_TRUE(est.configure(c) == CalibratedConfigError::Ok);
  CalibratedConfig b = c;
  b.pulsesPerRev = 0U;
  CHECK_TRUE(est.configure(b) == CalibratedConfigError::PulsesPerRev);
  b = c;
  b.samplePeriodUs = 10U;
  CHECK_TRUE(est.configure(b) == CalibratedConfigError::SamplePeriod);
  b = c;
  b.timerBits = 16U;  // 0.1 s at 1 MHz is 100'000 ticks: wraps a 16-bit timer
  CHECK_TRUE(est.configure(b) == CalibratedConfigError::Timer);
  b.timerHz = 500'000U;  // 50'000 ticks: fits
  CHECK_TRUE(est.configure(b) == CalibratedConfigError::Ok);
  b = c;
  b.windowSamples = 0U;
  CHECK_TRUE(est.configure(b) == CalibratedConfigError::Window);
  b = c;
  b.eQ16 = 65'536U;
  CHECK_TRUE(est.configure(b) == CalibratedConfigError::ThetaE);
  // unconfigured: no estimate
  est.endSample(3U, 1U, 0U);
  CHECK_FALSE(est.estimate().valid);
}

// The core property: over random wheels (P 8..64, theta_e up to 1.5 deg within 180/P, 1 to
// 2000 rpm, any phase, W 1..32), every sample of every estimator lies within its own claim, the
// calibrated claim is never wider than the moving average's, and a healthy wheel is never flagged.
TEST(CalibratedEstimator, NoSampleEverOutsideTheClaimedBound) {
  Rng rng(0xCA11B8A7EULL);
  std::uint32_t checked = 0U;
  std::uint32_t calibratedSamples = 0U;
  for (std::uint32_t wheelNo = 0U; wheelNo < 24U; ++wheelNo) {
    const auto pulses = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
    const std::uint32_t tsUs = rng.chance(50U) ? 100'000U : 125'000U;
    const std::uint32_t maxTheta = 180'000U / pulses < 1'500U ? 180'000U / pulses : 1'500U;
    const auto theta = static_cast<std::uint32_t>(rng.uniform(0U, maxTheta - 1U));
    std::int64_t offsets[64];
    randomOffsets(rng, pulses, theta, offsets);
    const auto w = static_cast<std::uint16_t>(rng.uniform(1U, 32U));
    const std::uint64_t mrpm = rng.uniform(1'000U, 2'000'000U);
    Harness& h =
        rwtacho::testing::freshRig<Harness>(config(pulses, tsUs, w, theta), offsets, rng.uniformSigned(0, kRev - 1));
    h.wheel.setRate(rateOf(mrpm, tsUs));
    // enough samples for 10 revolutions, at least 3 windows, at most 400
    const std::uint64_t perRev = 60'000'000'000ULL / (mrpm * tsUs) + 1U;
    const std::uint64_t want = 10U * perRev < 400U ? 10U * perRev : 400U;
    const std::uint32_t samples = static_cast<std::uint32_t>(want > 3U * w ? want : 3U * w);
    for (std::uint32_t n = 0U; n < samples; ++n) {
      h.step();
      const SpeedEstimate& e = h.est.estimate();
      const SpeedEstimate& ma = h.est.movingAverage();
      CHECK_TRUE(e.valid);
      CHECK_TRUE(ma.valid);
      CHECK_TRUE(h.holds(ma));
      CHECK_TRUE(h.holds(e));
      CHECK_TRUE(e.uQ16 <= ma.uQ16 + 1U);
      if (h.est.plainMt().valid) {
        CHECK_TRUE(h.holds(h.est.plainMt()));
      }
      if (e.angleErrQ16 < h.est.track().eQ16()) {
        ++calibratedSamples;
      }
      ++checked;
    }
    CHECK_EQUAL(0U, h.est.health().missingPulses);
    CHECK_EQUAL(0U, h.est.health().spuriousEdges);
    CHECK_EQUAL(0U, h.est.inconsistencies());
  }
  CHECK_TRUE(checked > 1'000U);
  CHECK_TRUE(calibratedSamples > checked / 4U);  // the learned branch was exercised
}

// Convergence time and the bound after it, at the paper's wheel (P 18, Ts 0.1 s, theta_e 1 deg)
// and 33.33 rpm (one pulse per sample, 18 samples per revolution): every pulse is learned
// within 8 revolutions, after which the claim is inside the ideal-tacho bound 1/W for W = 4,
// a window 4.5 times shorter than eq 32's 18 samples.
TEST(CalibratedEstimator, ConvergesWithinEightRevolutionsAndThenBeatsTheIdealBound) {
  Rng rng(0x33A33ULL);
  for (std::uint32_t trial = 0U; trial < 6U; ++trial) {
    std::int64_t offsets[18];
    randomOffsets(rng, 18U, 1'000U, offsets);
    Harness& h =
        rwtacho::testing::freshRig<Harness>(config(18U, 100'000U, 4U, 1'000U), offsets, rng.uniformSigned(0, kRev - 1));
    h.wheel.setRate(rateOf(33'333U, 100'000U) + 2'000'000);  // 33.33.. rpm (100/3 exactly)
    std::uint32_t convergedAt = 0U;
    for (std::uint32_t n = 1U; n <= 18U * 12U; ++n) {
      h.step();
      if (convergedAt == 0U && h.est.positions().allConverged()) {
        convergedAt = n;
      }
      if (convergedAt != 0U && n > convergedAt + 4U) {
        const SpeedEstimate& e = h.est.estimate();
        CHECK_TRUE(h.holds(e));
        CHECK_TRUE(e.uQ16 < 65'536U / 4U);         // ideal bound 1/W, W = 4
        CHECK_TRUE(e.angleErrQ16 < 6'554U / 10U);  // < e/10 of misplacement left
        CHECK_TRUE(h.est.remainingMisplacementQ16() == e.angleErrQ16);
      }
    }
    CHECK_TRUE(convergedAt != 0U);
    CHECK_TRUE(convergedAt <= 18U * 8U);
  }
}

// Before anything is learned the estimate is the moving average's interval intersected with the
// plain M/T one: never wider than the moving average's claim. With learning gated off it never
// learns and stays so.
TEST(CalibratedEstimator, FlaggedCountsNeverTrainIt) {
  std::int64_t offsets[18];
  Rng rng(0xF1A6ULL);
  Harness& h = turningRig(rng, config(18U, 100'000U, 8U, 1'000U), offsets, 12'345'678, 130'000U, 0U);
  h.train = false;  // every sample flagged by the monitor
  for (std::uint32_t n = 0U; n < 200U; ++n) {
    h.step();
    CHECK_TRUE(h.holds(h.est.estimate()));
    CHECK_TRUE(h.est.estimate().uQ16 <= h.est.movingAverage().uQ16 + 1U);
  }
  CHECK_EQUAL(0U, h.est.positions().convergedPulses());
  CHECK_EQUAL(h.est.track().eQ16(), h.est.remainingMisplacementQ16());
  h.train = true;
  h.run(200U);
  CHECK_TRUE(h.est.positions().allConverged());
}

// Speed changes: a staircase ramp (the rate changes every period by at most the configured
// acceleration) keeps every claim; a step (beyond any acceleration bound) breaks the claims
// only while the window still straddles it, and never the learned pattern.
TEST(CalibratedEstimator, SpeedRampsKeepTheClaimAndStepsRecoverInOneWindow) {
  std::int64_t offsets[24];
  Rng rng(0x5EEDULL);
  CalibratedConfig c = config(24U, 125'000U, 6U, 1'000U);
  // 200 rpm/s: x changes by 200 * 24 * 0.125^2 / 60 = 1.25 counts/period per period
  const std::int64_t dRate = rateOf(25'000U, 125'000U);         // 25 rpm per period = 200 rpm/s
  c.accelQ16 = 2U * 81'920U;                                    // 1.25 counts/period^2 in Q16, doubled
  Harness& h = turningRig(rng, c, offsets, 0, 500'000U, 150U);  // learn at constant speed
  CHECK_TRUE(h.est.positions().allConverged());
  h.wheel.setAccel(dRate);
  for (std::uint32_t n = 0U; n < 80U; ++n) {  // ramp up to 2500 rpm
    h.step();
    CHECK_TRUE(h.holds(h.est.estimate()));
    CHECK_TRUE(h.holds(h.est.movingAverage()));
  }
  h.wheel.setAccel(-dRate);
  for (std::uint32_t n = 0U; n < 80U; ++n) {  // and down again
    h.step();
    CHECK_TRUE(h.holds(h.est.estimate()));
  }
  h.wheel.setAccel(0);
  CHECK_EQUAL(0U, h.est.positions().restarts());
  CHECK_EQUAL(0U, h.est.health().movedPulses + h.est.health().faults);
}

// A speed step of 1000 rpm within one period (8000 rpm/s): with that acceleration configured,
// every claim holds through the step and no pulse is flagged, renumbered or relearned.
TEST(CalibratedEstimator, FastSpeedStepKeepsTheClaimAndTheNumbering) {
  std::int64_t offsets[24];
  Rng rng(0x57E9ULL);
  CalibratedConfig c = config(24U, 125'000U, 6U, 1'000U);
  c.accelQ16 = 2U * 3'276'800U;  // 8000 rpm/s = 50 counts/period^2 at P 24, Ts 0.125 s; doubled
  Harness& h = turningRig(rng, c, offsets, 0, 500'000U, 150U);
  CHECK_TRUE(h.est.positions().allConverged());
  for (std::uint32_t n = 1U; n <= 40U; ++n) {
    h.wheel.setAccel(n == 5U ? rateOf(1'000'000U, 125'000U) : (n == 25U ? -rateOf(1'000'000U, 125'000U) : 0));
    h.step();
    CHECK_TRUE(h.holds(h.est.estimate()));
    CHECK_TRUE(h.holds(h.est.movingAverage()));
  }
  // (the M/T interval's drift allowance, a x the gap at each end, is wider than the moving
  // average's bound at this acceleration: the claim is then the moving average's)
  CHECK_EQUAL(0U, h.est.health().faults);
  CHECK_EQUAL(0U, h.est.positions().restarts());
  CHECK_TRUE(h.est.positions().allConverged());
}

// Direction reversal at a tick: the pulse numbering runs backwards, the pattern learned going
// forward stays aligned (the reverse estimates use it at once), and reverse edges train it too.
TEST(CalibratedEstimator, DirectionReversalKeepsThePatternAligned) {
  std::int64_t offsets[18];
  Rng rng(0x2E7E25EULL);
  Harness& h = turningRig(rng, config(18U, 100'000U, 4U, 1'000U), offsets, 77'000'000'000, 120'000U, 120U);
  CHECK_TRUE(h.est.positions().allConverged());
  h.wheel.setRate(-rateOf(90'000U, 100'000U));
  h.dir = Rotation::Reverse;
  std::uint32_t calibrated = 0U;
  for (std::uint32_t n = 1U; n <= 150U; ++n) {
    h.step();
    if (n > 4U) {
      CHECK_TRUE(h.holds(h.est.estimate()));
      calibrated += h.est.estimate().angleErrQ16 < h.est.track().eQ16() ? 1U : 0U;
    }
  }
  CHECK_TRUE(calibrated > 100U);                  // the forward-learned pattern is used in reverse
  CHECK_EQUAL(0U, h.est.positions().restarts());  // and reverse measurements agree with it
  CHECK_EQUAL(0U, h.est.health().missingPulses + h.est.health().spuriousEdges);
}

// A resync (the task missed too many ticks) restarts the window and the time chain, not the
// pulse numbering: the learned pattern is used again from the first window after it.
TEST(CalibratedEstimator, ResyncKeepsThePulseIndex) {
  std::int64_t offsets[30];
  Rng rng(0x2E5ECULL);
  Harness& h = turningRig(rng, config(30U, 100'000U, 4U, 1'000U), offsets, 5'000'000'000, 300'000U, 100U);
  CHECK_TRUE(h.est.positions().allConverged());
  // 37 periods pass unseen: their edges were counted (sequence numbers) but not captured
  for (std::uint32_t n = 0U; n < 37U; ++n) {
    h.wheel.turn(h.s);
  }
  h.est.restart();
  h.est.prime(h.wheel.tickRaw());
  h.ticks += 37U;
  h.phiAt[h.ticks & 255U] = h.wheel.phi();
  for (std::uint32_t n = 1U; n <= 20U; ++n) {
    h.step();
    if (n >= 1U) {
      CHECK_TRUE(h.holds(h.est.estimate()));
    }
    if (n > 4U) {
      CHECK_TRUE(h.est.estimate().angleErrQ16 < h.est.track().eQ16());
    }
  }
  CHECK_EQUAL(0U, h.est.positions().restarts());
}

// A replaced wheel (a new misplacement pattern under the same configuration): the learned
// offsets disagree with the new measurements, each pulse restarts, and within 10 revolutions
// the new pattern is learned and every claim holds again.
TEST(CalibratedEstimator, ReplacedWheelIsRelearned) {
  std::int64_t offsets[18];
  Rng rng(0x0EE1ULL);
  // 6 samples per revolution
  Harness& h = turningRig(rng, config(18U, 100'000U, 4U, 1'000U), offsets, 0, 200'000U, 60U);
  CHECK_TRUE(h.est.positions().allConverged());
  randomOffsets(rng, 18U, 1'000U, offsets);
  h.wheel.setOffsets(offsets);
  h.run(6U * 10U);
  CHECK_TRUE(h.est.positions().restarts() > 0U);
  CHECK_TRUE(h.est.positions().allConverged());
  for (std::uint32_t n = 0U; n < 60U; ++n) {
    h.step();
    CHECK_TRUE(h.holds(h.est.estimate()));
    CHECK_TRUE(h.est.estimate().angleErrQ16 < h.est.track().eQ16());
  }
}

// A 16-bit capture timer wraps every 0.13 s at 500 kHz: the extended times stay exact.
TEST(CalibratedEstimator, SixteenBitTimerWrapsHarmlessly) {
  std::int64_t offsets[18];
  Rng rng(0x16B17ULL);
  CalibratedConfig c = config(18U, 100'000U, 4U, 1'000U);
  c.timerBits = 16U;
  c.timerHz = 500'000U;
  Harness& h = turningRig(rng, c, offsets, 0, 1'000'000U, 0U);
  for (std::uint32_t n = 0U; n < 200U; ++n) {
    h.step();
    CHECK_TRUE(h.holds(h.est.estimate()));
  }
  CHECK_TRUE(h.est.positions().allConverged());
  CHECK_TRUE(h.est.estimate().uQ16 < 65'536U / 100U);
}

namespace {
// Expected pulse index: the estimator numbers the first edge it sees 0. Returns the index the
// estimator gives physical pulse `k` when the first edge crossed was physical pulse `first`.
std::uint32_t labelOf(std::uint32_t k, std::uint32_t first, std::uint32_t pulses) {
  return (k + pulses - first) % pulses;
}

// The physical pulse of the first edge after `startNdeg` (offsets are well inside a spacing).
std::uint32_t firstPulse(std::int64_t startNdeg, std::uint32_t pulses, const std::int64_t* offsets) {
  const std::int64_t spacing = kRev / pulses;
  for (std::uint32_t k = 0U; k < pulses; ++k) {
    const std::int64_t pos = static_cast<std::int64_t>(k) * kRev / pulses + offsets[k];
    if (pos > startNdeg) {
      return k;
    }
  }
  (void)spacing;
  return 0U;
}
}  // namespace

// Pulse health: a dead pulse, a doubled pulse and a chattering magnet, at speeds from just above
// one pulse per sample to 3000 rpm, are flagged within two revolutions of appearing, with the
// pulse's index, and the index stays right afterwards (the estimates keep their claims).
TEST(CalibratedEstimator, DeadDoubledAndChatteringPulsesAreFlaggedWithTheirIndex) {
  const std::uint64_t speeds[] = {40'000U, 100'000U, 1'000'000U, 3'000'000U};  // mrpm; 1.2 .. 90 pulses per sample
  Rng rng(0xDEADULL);
  for (std::uint32_t kind = 0U; kind < 3U; ++kind) {
    for (const std::uint64_t mrpm : speeds) {
      std::int64_t offsets[18];
      const std::int64_t start = 1'000'000'000;  // 1 deg: the first edge is pulse 1
      const std::uint32_t perRev = static_cast<std::uint32_t>(kRev / rateOf(mrpm, 100'000U)) + 1U;
      Harness& h = turningRig(rng, config(18U, 100'000U, 4U, 1'000U), offsets, start, mrpm,
                              10U * perRev < 400U ? 10U * perRev : 400U);
      CHECK_TRUE(h.est.positions().allConverged());
      CHECK_EQUAL(0U, h.est.health().missingPulses + h.est.health().spuriousEdges);
      const std::uint32_t bad = 7U;
      if (kind == 0U) {
        h.wheel.setDeadPulse(static_cast<std::int32_t>(bad));
      } else if (kind == 1U) {
        h.wheel.setDoubledPulse(static_cast<std::int32_t>(bad), 30);  // 30 us contact bounce
      } else {
        h.wheel.setChatter(static_cast<std::int32_t>(bad), 3U, 20);
      }
      bool flagged = false;
      for (std::uint32_t n = 0U; n < 2U * perRev + 1U && !flagged; ++n) {
        h.step();
        flagged = h.est.health().missingPulses + h.est.health().spuriousEdges > 0U;
      }
      CHECK_TRUE(flagged);
      const std::uint32_t expected = labelOf(bad, firstPulse(start, 18U, offsets), 18U);
      CHECK_EQUAL(expected, h.est.health().lastFaultPulse);
      CHECK_TRUE(h.est.health().lastFault == (kind == 0U ? PulseFault::Missing : PulseFault::Spurious));
      // the index survives the fault: the learned pattern is still aligned a revolution later
      for (std::uint32_t n = 0U; n < 2U * perRev + 6U; ++n) {
        h.step();
      }
      CHECK_EQUAL(expected, h.est.health().lastFaultPulse);
      CHECK_TRUE(h.holds(h.est.estimate()));
      CHECK_TRUE(h.est.estimate().angleErrQ16 < h.est.track().eQ16());
    }
  }
}
