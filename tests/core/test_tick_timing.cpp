// Tick timing in the band (issue 8, item 4): the counter is latched at tick-ISR entry, so every
// sample boundary carries the interrupt latency, which moves the counted angle by the latency
// times the pulse rate. TachoConfig::tickTimingUs bounds it and the band includes it.
// Exact edge timelines (edge_timeline.hpp), latency per tick uniform in [0, d] with the
// extremes 0 and d drawn one time in four.
#include <CppUTest/TestHarness.h>
#include <cstdint>
#include <cstdio>

#include "edge_timeline.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "tacho_drive.hpp"

using rwtacho::core::ConfigError;
using rwtacho::core::SpeedTask;
using rwtacho::core::TachoConfig;
using rwtacho::testing::EdgeTimeline;
using rwtacho::testing::flaggedBand;
using rwtacho::testing::Rng;
using rwtacho::testing::TachoDrive;

namespace {

/// Alarms over `wheels` wheels of `samples` samples each, random speed 100..6000 rpm, random
/// misplacement within theta_e, the tick latched late by up to `latencyUs`.
std::uint32_t alarms(const TachoConfig& c, std::uint32_t latencyUs, std::uint32_t wheels, std::uint32_t samples,
                     std::uint64_t seed) {
  Rng rng(seed);
  std::uint32_t a = 0U;
  for (std::uint32_t w = 0U; w < wheels; ++w) {
    SpeedTask<> task;
    LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(c)));
    std::int64_t off[256];
    rwtacho::testing::randomOffsets(rng, c.pulsesPerRev, c.thetaEMilliDeg, off);
    EdgeTimeline wheel(c.pulsesPerRev, off, rng.uniformSigned(0, EdgeTimeline::kRevNdeg - 1),
                       EdgeTimeline::rateOfRpm(static_cast<std::int64_t>(rng.uniform(100U, 6000U))));
    TachoDrive drive(task, wheel, c.samplePeriodUs);
    drive.rng = &rng;
    drive.latencyUs = latencyUs;
    (void)drive.tick();
    for (std::uint32_t n = 0U; n < samples; ++n) {
      a += flaggedBand(drive.tick()) ? 1U : 0U;
    }
  }
  return a;
}

TachoConfig reviewConfig(std::uint32_t tickTimingUs) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.pulsesPerRev = 256U;
  c.samplePeriodUs = 10'000U;
  c.thetaEMilliDeg = 100U;
  c.maxAccelRpmPerSec = 0U;
  c.persistSamples = 1U;
  c.tickTimingUs = tickTimingUs;
  return c;
}

}  // namespace

TEST_GROUP(TickTiming){};

// Before issue 8 (no timing term; the same timelines on the base core): 0 / 9 / 71 / 1278 alarms
// in 40 000 samples for d = 0 / 10 / 20 / 50 us.
TEST(TickTiming, LatencyWithinTheBoundNeverAlarmsAtP256Ts10ms) {
  const std::uint32_t ds[3] = {10U, 20U, 50U};
  for (std::uint32_t d : ds) {
    UNSIGNED_LONGS_EQUAL(0U, alarms(reviewConfig(d), d, 40U, 1000U, 0x71C0U + d));
  }
  // the term is what makes the difference: without it the same latency alarms
  const std::uint32_t without = alarms(reviewConfig(0U), 50U, 40U, 1000U, 0x71C0U + 50U);
  std::printf("\ntick latency 50 us with tickTimingUs 0: %u alarms in 40000 samples\n", static_cast<unsigned>(without));
  CHECK_TRUE(without > 100U);
}

// Before: the default configuration at Ts 10 ms (maxAccel 0) gave 0 / 1 / 38 alarms for
// d = 50 / 100 / 200 us.
TEST(TickTiming, DefaultConfigAtTs10msWithA200usTick) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.samplePeriodUs = 10'000U;
  c.maxAccelRpmPerSec = 0U;
  c.persistSamples = 1U;
  c.tickTimingUs = 200U;
  UNSIGNED_LONGS_EQUAL(0U, alarms(c, 200U, 40U, 1000U, 0xD200U));
  c.tickTimingUs = 0U;
  CHECK_TRUE(alarms(c, 200U, 40U, 1000U, 0xD200U) > 0U);
}

TEST(TickTiming, BoundIsValidatedAndHasADocumentedDefault) {
  TachoConfig c = rwtacho::core::defaultConfig();
  UNSIGNED_LONGS_EQUAL(50U, c.tickTimingUs);
  UNSIGNED_LONGS_EQUAL(rwtacho::core::cfg::kDefaultTickTimingUs, c.tickTimingUs);
  c.tickTimingUs = c.samplePeriodUs / 2U;
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::Ok);
  c.tickTimingUs = c.samplePeriodUs / 2U + 1U;
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::TickTimingOutOfRange);
  // d / Ts in Q16 periods, rounded up: 50 us of 0.1 s is 1/2000 period -> ceil(32.768) = 33
  c.tickTimingUs = 50U;
  UNSIGNED_LONGS_EQUAL(33U, rwtacho::core::derive(c).timingQ16);
}
