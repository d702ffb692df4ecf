// No false alarm over the whole accepted range, tick timing included (issue 8, "Done when"):
// random configurations anywhere validate() accepts (P 1..256, Ts 1 ms..2 s with P Ts >= 1832 us,
// window 1..128, theta_e up to just below 360/P or the ideal model, maxRpm up to 32 767,
// maxAccel up to 1e5 rpm/s, tickTimingUs up to Ts/2, 8/16/32-bit counters, both reference
// sources), wheels within those bounds on exact edge timelines, the tick latched late by up to
// tickTimingUs: never a band flag. RWTACHO_SWEEP_SCALE multiplies the wheels (core_sweep, host).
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
using rwtacho::core::TachoModel;
using rwtacho::core::TachoTelemetry;
using rwtacho::fx::RpmQ16;
using rwtacho::testing::EdgeTimeline;
using rwtacho::testing::flaggedBand;
using rwtacho::testing::hasBit;
using rwtacho::testing::Rng;
using rwtacho::testing::TachoDrive;
namespace status = rwtacho::core::status;

namespace {

/// Log-uniform-ish draw in [lo, hi]: a uniform exponent, then uniform inside the decade.
std::uint64_t spread(Rng& rng, std::uint64_t lo, std::uint64_t hi) {
  if (rng.chance(10U)) {
    return rng.chance(50U) ? lo : hi;  // the limits themselves
  }
  std::uint64_t top = lo;
  const std::uint64_t steps = rng.uniform(0U, 24U);
  for (std::uint64_t i = 0U; i < steps && top < hi; ++i) {
    top = top * 2U + 1U;
  }
  top = top > hi ? hi : top;
  return rng.uniform(lo, top);
}

TachoConfig randomAcceptedConfig(Rng& rng) {
  TachoConfig c = rwtacho::core::defaultConfig();
  for (int attempt = 0; attempt < 100; ++attempt) {
    c.pulsesPerRev = static_cast<std::uint32_t>(spread(rng, 1U, 256U));
    c.samplePeriodUs = static_cast<std::uint32_t>(spread(rng, 1'000U, 2'000'000U));
    c.windowSamples = static_cast<std::uint16_t>(spread(rng, 1U, 128U));
    c.tachoModel = rng.chance(15U) ? TachoModel::Ideal : TachoModel::Nonuniform;
    const std::uint32_t below = 360'000U / c.pulsesPerRev - (360'000U % c.pulsesPerRev == 0U ? 1U : 0U);
    const std::uint32_t thetaMax = rng.chance(80U) ? 180'000U / c.pulsesPerRev : below;
    c.thetaEMilliDeg = c.tachoModel == TachoModel::Ideal ? 0U : static_cast<std::uint32_t>(rng.uniform(0U, thetaMax));
    c.maxRpm = static_cast<std::uint32_t>(spread(rng, 1U, 32'767U));
    c.maxAccelRpmPerSec = rng.chance(30U) ? 0U : static_cast<std::uint32_t>(spread(rng, 1U, 100'000U));
    c.tickTimingUs = rng.chance(20U) ? 0U : static_cast<std::uint32_t>(spread(rng, 0U, c.samplePeriodUs / 2U));
    c.referenceSource = rng.chance(30U) ? ReferenceSource::External : ReferenceSource::OwnAverage;
    c.persistSamples = 1U;
    const std::uint8_t widths[3] = {8U, 16U, 32U};
    c.counterWidthBits = widths[rng.uniform(0U, 2U)];
    ConfigError err = rwtacho::core::validate(c);
    if (err == ConfigError::CounterTooNarrow) {
      c.counterWidthBits = 32U;
      err = rwtacho::core::validate(c);
    }
    if (err == ConfigError::Ok) {
      return c;
    }
  }
  return rwtacho::core::defaultConfig();
}

}  // namespace

TEST_GROUP(HealthySweep){};

TEST(HealthySweep, NoFalseAlarmOverTheWholeAcceptedRangeWithTickTiming) {
  Rng rng(0x5EE9C0DEULL);
  const std::uint32_t wheels = 300U * RWTACHO_SWEEP_SCALE;
  std::uint64_t checked = 0U;
  std::uint64_t falseAlarms = 0U;
  std::uint32_t withTiming = 0U;
  for (std::uint32_t n = 0U; n < wheels; ++n) {
    const TachoConfig c = randomAcceptedConfig(rng);
    SpeedTask<> task;
    LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(c)));
    // misplacement strictly inside theta_e (the nominal positions are rounded to the ndeg)
    std::int64_t off[256];
    rwtacho::testing::randomOffsets(rng, c.pulsesPerRev, c.thetaEMilliDeg, off);
    const std::int64_t maxRate = EdgeTimeline::rateOfRpm(c.maxRpm);
    const bool external = c.referenceSource == ReferenceSource::External;
    std::int64_t rate = rng.chance(5U) ? 0 : rng.uniformSigned(0, maxRate);
    std::int64_t step = EdgeTimeline::rateStepOf(c.maxAccelRpmPerSec, c.samplePeriodUs);
    if (external) {
      // the commanded speed (whole rpm) with a tolerance; the wheel holds a speed inside it
      const auto cmd = static_cast<std::int32_t>(rng.uniform(0U, c.maxRpm));
      const auto tol = static_cast<std::int32_t>(rng.uniform(0U, 50U));
      task.setExternalReference(RpmQ16::fromInt(cmd), RpmQ16::fromInt(tol));
      const std::int64_t lo = EdgeTimeline::rateOfRpm(cmd - tol < 0 ? 0 : cmd - tol);
      const std::int64_t hi =
          EdgeTimeline::rateOfRpm(cmd + tol > static_cast<std::int32_t>(c.maxRpm) ? c.maxRpm : cmd + tol);
      rate = rng.uniformSigned(lo, hi);
      step = 0;
    }
    EdgeTimeline wheel(c.pulsesPerRev, off, rng.uniformSigned(0, EdgeTimeline::kRevNdeg - 1), rate);
    TachoDrive drive(task, wheel, c.samplePeriodUs);
    drive.widthBits = c.counterWidthBits;
    drive.counter = rng.next();
    drive.rng = &rng;
    drive.latencyUs = c.tickTimingUs;
    withTiming += c.tickTimingUs != 0U ? 1U : 0U;
    std::int64_t accel = rng.chance(50U) ? step : -step;
    (void)drive.tick();
    const std::uint32_t samples = c.windowSamples + 25U;
    for (std::uint32_t i = 0U; i < samples; ++i) {
      if (rng.chance(10U)) {
        accel = rng.uniformSigned(-step, step);
      }
      const std::int64_t r = wheel.rate() + accel;
      wheel.setRate(r < 0 ? 0 : (r > maxRate ? maxRate : r));
      const TachoTelemetry& t = drive.tick();
      checked += hasBit(t, status::kBandChecked) ? 1U : 0U;
      if (flaggedBand(t) || hasBit(t, status::kImplausibleCount)) {
        ++falseAlarms;
        if (falseAlarms <= 3U) {
          std::printf("\nfalse alarm: P %" PRIu32 " Ts %" PRIu32 " W %u theta %" PRIu32 " model %u maxRpm %" PRIu32
                      " accel %" PRIu32 " timing %" PRIu32 " ext %d: count %" PRIu32 " band %" PRIu32 "..%" PRIu32 "\n",
                      c.pulsesPerRev, c.samplePeriodUs, static_cast<unsigned>(c.windowSamples), c.thetaEMilliDeg,
                      static_cast<unsigned>(c.tachoModel), c.maxRpm, c.maxAccelRpmPerSec, c.tickTimingUs,
                      external ? 1 : 0, t.count, t.bandLo, t.bandHi);
        }
      }
    }
  }
  std::printf(
      "\nhealthy sweep: %" PRIu32 " wheels (%" PRIu32 " with tick timing), %llu samples checked, %llu false alarms\n",
      wheels, withTiming, static_cast<unsigned long long>(checked), static_cast<unsigned long long>(falseAlarms));
  UNSIGNED_LONGS_EQUAL(0U, falseAlarms);
  CHECK_TRUE(checked > 10'000U * RWTACHO_SWEEP_SCALE);
}
