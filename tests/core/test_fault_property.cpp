// Property (issue 8, "Done when"): from a random healthy start, a persistent fault of each kind
// (dead pulses, doubled edges, a burst of spurious pulses in every sample, a counter that sticks)
// with both reference sources. The rule the docs state (docs/flight-core.md 4.5):
//   a sample whose count the fault moves by more than 2U + 2e + 2 counts is flagged, where U is
//   the band's uncertainty against the clean reference: with the own average, the held window
//   aged by the g samples since the fault began (U grows by a per sample: physics), with an
//   external reference the commanded speed's tolerance (U constant);
//   the fault latches persistSamples such samples after it began and stays latched while they
//   last. A fault that moves a count by less is indistinguishable from a healthy wheel under
//   that reference (undetectable by that rule) and is only counted here.
// The test computes U, e and the fault's shift itself (exact edge timelines, its own bound).
#include <CppUTest/TestHarness.h>
#include <cinttypes>
#include <cstdint>
#include <cstdio>

#include "edge_timeline.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "tacho_drive.hpp"

#ifndef RWTACHO_SWEEP_SCALE
#define RWTACHO_SWEEP_SCALE 1
#endif

using rwtacho::core::ConfigError;
using rwtacho::core::ReferenceSource;
using rwtacho::core::SpeedTask;
using rwtacho::core::TachoConfig;
using rwtacho::core::TachoTelemetry;
using rwtacho::fx::RpmQ16;
using rwtacho::testing::EdgeTimeline;
using rwtacho::testing::Fault;
using rwtacho::testing::flaggedBand;
using rwtacho::testing::hasBit;
using rwtacho::testing::Rng;
using rwtacho::testing::TachoDrive;
namespace status = rwtacho::core::status;

namespace {

struct Tally {
  std::uint32_t trials = 0U;
  std::uint32_t visibleFromStart = 0U;  // the fault moved its first persistSamples counts by more than the rule
  std::uint32_t undetectable = 0U;      // it did not: the rule of item 1 says it may pass
  std::uint32_t visibleForGood = 0U;    // visible for the whole fault (never learnable)
  std::uint64_t assertedSamples = 0U;
};

constexpr std::uint32_t kFaultSamples = 120U;

void trial(Rng& rng, Fault kind, bool external, Tally& tally) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.pulsesPerRev = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
  c.samplePeriodUs = static_cast<std::uint32_t>(rng.uniform(10'000U, 500'000U));
  c.windowSamples = static_cast<std::uint16_t>(rng.uniform(1U, 64U));
  c.thetaEMilliDeg = static_cast<std::uint32_t>(rng.uniform(0U, 180'000U / c.pulsesPerRev));
  c.maxRpm = 10'000U;
  c.maxAccelRpmPerSec = rng.chance(40U) ? 0U : static_cast<std::uint32_t>(rng.uniform(1U, 2'000U));
  c.tickTimingUs = rng.chance(30U) ? 0U : static_cast<std::uint32_t>(rng.uniform(0U, c.samplePeriodUs / 100U));
  c.persistSamples = static_cast<std::uint16_t>(rng.uniform(1U, 5U));
  c.clearSamples = static_cast<std::uint16_t>(rng.uniform(1U, 20U));
  c.referenceSource = external ? ReferenceSource::External : ReferenceSource::OwnAverage;
  SpeedTask<> task;
  LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(c)));

  // speed: 4..150 counts per period, below 9000 rpm
  const double oneCountRpm = 60.0 / (c.pulsesPerRev * (c.samplePeriodUs * 1e-6));
  double rpm = oneCountRpm * static_cast<double>(rng.uniform(4U, 150U));
  rpm = rpm > 9'000.0 ? 9'000.0 : rpm;
  const auto rpmInt = static_cast<std::int64_t>(rpm) + 1;
  std::int64_t off[64];
  rwtacho::testing::randomOffsets(rng, c.pulsesPerRev, c.thetaEMilliDeg, off);
  EdgeTimeline wheel(c.pulsesPerRev, off, rng.uniformSigned(0, EdgeTimeline::kRevNdeg - 1),
                     EdgeTimeline::rateOfRpm(rpmInt));
  TachoDrive drive(task, wheel, c.samplePeriodUs);
  drive.rng = &rng;
  drive.latencyUs = c.tickTimingUs;

  // the test's own bound (docs/flight-core.md 4.3-4.5), counts, rounded generously upward
  const double ts = c.samplePeriodUs * 1e-6;
  const double e = 2.0 * (c.thetaEMilliDeg * 1e-3) * c.pulsesPerRev / 360.0 + 2.0 / 65536.0;
  const double maxCounts = static_cast<double>(task.derived().maxCountsPerPeriod);
  const double d = c.tickTimingUs * 1e-6 / ts + 1.0 / 65536.0;
  double tolRpm = 0.0;
  double uBase = 0.0;
  double a = 0.0;
  double timing = 0.0;
  const double w = c.windowSamples;
  if (external) {
    // commanded speed = the true speed, tolerance 0.05..2 %
    tolRpm = rpm * static_cast<double>(rng.uniform(5U, 200U)) * 1e-4 + 1.0;
    task.setExternalReference(RpmQ16::fromInt(static_cast<std::int32_t>(rpmInt)),
                              RpmQ16::fromInt(static_cast<std::int32_t>(tolRpm)));
    uBase = static_cast<std::int32_t>(tolRpm) * c.pulsesPerRev * ts / 60.0 + 3.0 / 65536.0;
    timing = maxCounts * d + 2.0 / 65536.0;
  } else {
    uBase = (1.0 + e) / w + 3.0 / 65536.0;
    a = c.maxAccelRpmPerSec * c.pulsesPerRev * ts * ts / 60.0 + 3.0 / 65536.0;
    timing = maxCounts * d * (1.0 + 1.0 / w) + 4.0 / 65536.0;
  }
  const std::int64_t rateStep = external ? 0 : EdgeTimeline::rateStepOf(c.maxAccelRpmPerSec, c.samplePeriodUs);
  const std::int64_t maxRate = EdgeTimeline::rateOfRpm(c.maxRpm - 500);
  std::int64_t accel = rng.chance(50U) ? rateStep : -rateStep;
  const auto turn = [&] {
    if (rng.chance(10U)) {
      accel = rng.uniformSigned(-rateStep, rateStep);
    }
    std::int64_t r = wheel.rate() + accel;
    r = r < EdgeTimeline::rateOfRpm(1) ? EdgeTimeline::rateOfRpm(1) : (r > maxRate ? maxRate : r);
    wheel.setRate(r);
  };

  (void)drive.tick();  // primes
  for (std::uint32_t n = 0U; n < c.windowSamples + 20U; ++n) {
    turn();
    const TachoTelemetry& t = drive.tick();
    CHECK_FALSE(flaggedBand(t));  // a healthy start
  }
  switch (kind) {
    case Fault::DeadPulses: {
      const std::uint32_t m = static_cast<std::uint32_t>(rng.uniform(1U, c.pulsesPerRev / 2U));
      for (std::uint32_t i = 0U; i < m; ++i) {
        wheel.kill(static_cast<std::uint32_t>(rng.uniform(0U, c.pulsesPerRev - 1U)));
      }
      break;
    }
    case Fault::Burst: drive.burstPulses = static_cast<std::uint32_t>(rng.uniform(1U, 300U)); break;
    default: break;
  }
  drive.fault = kind;
  bool visible = true;  // every fault sample so far moved by more than the rule
  std::uint32_t visibleRun = 0U;
  for (std::uint32_t g = 0U; g < kFaultSamples; ++g) {
    turn();
    const TachoTelemetry& t = drive.tick();
    const double shift = static_cast<double>(t.count) - static_cast<double>(drive.lastHealthyCount);
    const double lag = external ? 0.0 : w + 2.0 * g;
    const double bigU = uBase + a * (lag + 1.0) / 2.0 + timing;
    const double rule = 2.0 * bigU + 2.0 * e + 2.0;
    visible = visible && (shift > rule || -shift > rule);
    if (!visible) {
      break;
    }
    ++visibleRun;
    ++tally.assertedSamples;
    CHECK_TRUE(flaggedBand(t));
    CHECK_TRUE(hasBit(t, status::kNotTrustworthy));
    if (g + 1U >= c.persistSamples) {
      if (!hasBit(t, status::kFaultLatched)) {
        std::printf("\n%s %s: not latched at fault sample %" PRIu32 " (persist %u)\n",
                    rwtacho::testing::faultName(kind), external ? "external" : "own", g,
                    static_cast<unsigned>(c.persistSamples));
      }
      CHECK_TRUE(hasBit(t, status::kFaultLatched));  // latched in time, and never cleared while visible
    }
  }
  ++tally.trials;
  if (visibleRun >= c.persistSamples) {
    ++tally.visibleFromStart;
    tally.visibleForGood += visibleRun == kFaultSamples ? 1U : 0U;
  } else {
    ++tally.undetectable;
  }
}

void runKind(Fault kind, bool external, std::uint64_t seed, std::uint32_t minVisible) {
  Rng rng(seed);
  Tally tally;
  const std::uint32_t trials = 60U * RWTACHO_SWEEP_SCALE;
  for (std::uint32_t i = 0U; i < trials; ++i) {
    trial(rng, kind, external, tally);
  }
  std::printf("\nfault %-13s %-8s: %" PRIu32 " trials, %" PRIu32 " visible from the start (%" PRIu32 " for all %" PRIu32
              " samples), %" PRIu32 " below the rule, %llu samples asserted",
              rwtacho::testing::faultName(kind), external ? "external" : "own", tally.trials, tally.visibleFromStart,
              tally.visibleForGood, kFaultSamples, tally.undetectable,
              static_cast<unsigned long long>(tally.assertedSamples));
  CHECK_TRUE(tally.visibleFromStart >= minVisible * RWTACHO_SWEEP_SCALE);
}

}  // namespace

TEST_GROUP(FaultProperty){};

TEST(FaultProperty, DeadPulsesOwnAverage) { runKind(Fault::DeadPulses, false, 0xDEAD0001U, 10U); }
TEST(FaultProperty, DeadPulsesExternal) { runKind(Fault::DeadPulses, true, 0xDEAD0002U, 20U); }
TEST(FaultProperty, DoubledEdgesOwnAverage) { runKind(Fault::DoubledEdges, false, 0xD0B10001U, 15U); }
TEST(FaultProperty, DoubledEdgesExternal) { runKind(Fault::DoubledEdges, true, 0xD0B10002U, 40U); }
TEST(FaultProperty, BurstOwnAverage) { runKind(Fault::Burst, false, 0xB0250001U, 10U); }
TEST(FaultProperty, BurstExternal) { runKind(Fault::Burst, true, 0xB0250002U, 40U); }
TEST(FaultProperty, StuckCounterOwnAverage) { runKind(Fault::Stuck, false, 0x57C40001U, 15U); }
TEST(FaultProperty, StuckCounterExternal) { runKind(Fault::Stuck, true, 0x57C40002U, 40U); }
