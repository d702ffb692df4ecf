// The accepted configuration range against the formats (issue 8, items 2, 9, 10): every value
// validate() accepts is held without saturating, and what a format cannot hold is refused with
// its own error.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "edge_timeline.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "tacho_drive.hpp"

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
using rwtacho::testing::TachoDrive;
namespace status = rwtacho::core::status;

TEST_GROUP(ConfigRange){};

// Item 2. Before: the external reference converted through the 32-bit CountQ16 (65 535 counts at
// most): P 256, Ts 1 s, 20 000 +- 10 rpm gave the band 65 491..65 581 for a true 85 333, every
// sample flagged high, latched at the third.
TEST(ConfigRange, ExternalReferenceAboveSixtyFiveThousandCountsDoesNotSaturate) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.pulsesPerRev = 256U;
  c.samplePeriodUs = 1'000'000U;
  c.thetaEMilliDeg = 100U;
  c.maxRpm = 32'767U;
  c.referenceSource = ReferenceSource::External;
  SpeedTask<> task;
  LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(c)));
  task.setExternalReference(RpmQ16::fromInt(20'000), RpmQ16::fromInt(10));
  EdgeTimeline wheel(256U, nullptr, 1'000, EdgeTimeline::rateOfRpm(20'000));
  TachoDrive drive(task, wheel, c.samplePeriodUs);
  (void)drive.tick();
  for (int n = 0; n < 10; ++n) {
    const TachoTelemetry& t = drive.tick();
    CHECK_TRUE(hasBit(t, status::kBandChecked));
    CHECK_FALSE(flaggedBand(t) || hasBit(t, status::kFaultLatched));
    CHECK_TRUE(t.count == 85'333U || t.count == 85'334U);
    // 20 000 rpm x 256 / 60 = 85 333.33 counts, Q16 floor
    UNSIGNED_LONGS_EQUAL(85'333ULL * 65536ULL + 21'845ULL, t.refCountQ16);
    CHECK_TRUE(t.bandLo <= 85'333U && t.bandHi >= 85'334U && t.bandLo > 85'280U && t.bandHi < 85'390U);
  }
}

// Item 2, every corner of the accepted range: P 1 and 256, Ts at its limits (P Ts >= 1832 us),
// maxRpm 32 767, window 1 and 128, both references, the wheel at maxRpm: the reference, the
// average and the band are the exact values, nothing saturates (before: avgCountQ16 and
// refCountQ16 stuck at 65 536.00 at 20 000 rpm, P 256, Ts 2 s).
TEST(ConfigRange, NothingSaturatesAtTheCornersOfTheAcceptedRange) {
  const std::uint32_t ps[2] = {1U, 256U};
  const std::uint32_t tss[3] = {1'000U, 1'832U, 2'000'000U};
  const std::uint16_t windows[2] = {1U, 128U};
  std::uint32_t corners = 0U;
  for (std::uint32_t p : ps) {
    for (std::uint32_t ts : tss) {
      for (std::uint16_t w : windows) {
        for (int ext = 0; ext < 2; ++ext) {
          TachoConfig c = rwtacho::core::defaultConfig();
          c.pulsesPerRev = p;
          c.samplePeriodUs = ts;
          c.windowSamples = w;
          c.thetaEMilliDeg = 0U;
          c.maxRpm = 32'767U;
          c.maxAccelRpmPerSec = 100'000U;
          c.tickTimingUs = ts / 2U;
          c.referenceSource = ext != 0 ? ReferenceSource::External : ReferenceSource::OwnAverage;
          if (std::uint64_t{p} * ts < 1'832U) {
            CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::CountSpeedOutOfRange);
            continue;
          }
          SpeedTask<> task;
          LONGS_EQUAL(static_cast<int>(ConfigError::Ok), static_cast<int>(task.configure(c)));
          task.setExternalReference(RpmQ16::fromInt(32'767), RpmQ16::fromInt(0));
          EdgeTimeline wheel(p, nullptr, 0, EdgeTimeline::rateOfRpm(32'767));
          TachoDrive drive(task, wheel, ts);
          (void)drive.tick();
          TachoTelemetry t{};
          for (std::uint32_t n = 0U; n < w + 3U; ++n) {
            t = drive.tick();
            CHECK_FALSE(flaggedBand(t) || hasBit(t, status::kImplausibleCount));
          }
          // exact counts per period: 32 767 P Ts / 60e6, in Q16
          const std::uint64_t exactQ16 = (32'767ULL * p * ts << 16U) / 60'000'000ULL;
          CHECK_TRUE(hasBit(t, status::kBandChecked) && hasBit(t, status::kAvgValid));
          CHECK_TRUE(t.avgCountQ16 + 65536U * 2U / w + 2U >= exactQ16 &&
                     t.avgCountQ16 <= exactQ16 + 65536U * 2U / w + 2U);
          if (ext != 0) {
            CHECK_TRUE(t.refCountQ16 + 2U >= exactQ16 && t.refCountQ16 <= exactQ16);
          }
          // within the format, not saturated (a single count may read above 32 767 rpm: at
          // maxRpm a sample can hold one pulse more than the exact count, kSpeedSaturated)
          // the average of 128 samples is inside the format; of one sample it may be one count
          // above 32 767 rpm, and then it saturates and says so
          if (w == 128U) {
            CHECK_TRUE(t.avgSpeedRpmQ16 > 32'000 * 65536 && t.avgSpeedRpmQ16 < rwtacho::fx::kRpmQ16Max);
          } else if (t.avgSpeedRpmQ16 == rwtacho::fx::kRpmQ16Max) {
            CHECK_TRUE(hasBit(t, status::kSpeedSaturated));
          }
          ++corners;
        }
      }
    }
  }
  UNSIGNED_LONGS_EQUAL(20U, corners);  // P 1 at Ts 1 ms is refused
}

// Item 9. Before: P 1, Ts 1 ms was accepted and every count read 32 768 rpm, saturated.
TEST(ConfigRange, OneCountBeyondTheSpeedFormatIsRefused) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.pulsesPerRev = 1U;
  c.samplePeriodUs = 1'000U;
  c.thetaEMilliDeg = 0U;
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::CountSpeedOutOfRange);
  c.samplePeriodUs = 1'831U;  // 60 / 1.831 ms = 32 769 rpm
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::CountSpeedOutOfRange);
  c.samplePeriodUs = 1'832U;  // 32 751 rpm
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::Ok);
  c.pulsesPerRev = 2U;
  c.samplePeriodUs = 1'000U;  // P Ts = 2 ms: 30 000 rpm
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::Ok);
  // every accepted P x Ts: one count in one period is inside the format
  for (std::uint32_t p = 1U; p <= 256U; ++p) {
    const std::uint32_t ts = (1'832U + p - 1U) / p < 1'000U ? 1'000U : (1'832U + p - 1U) / p;
    CHECK_TRUE(rwtacho::model::fixed::speedFromCountsQ16(1U, 1U, p, ts).raw < rwtacho::fx::kRpmQ16Max);
  }
}

// Item 10. Before: anything not Nonuniform was silently Ideal, and any reference source value
// other than External was OwnAverage.
TEST(ConfigRange, OutOfRangeEnumeratorsAreRefused) {
  TachoConfig c = rwtacho::core::defaultConfig();
  c.tachoModel = static_cast<TachoModel>(7);
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::TachoModelOutOfRange);
  c = rwtacho::core::defaultConfig();
  c.referenceSource = static_cast<ReferenceSource>(2);
  CHECK_TRUE(rwtacho::core::validate(c) == ConfigError::ReferenceSourceOutOfRange);
}
