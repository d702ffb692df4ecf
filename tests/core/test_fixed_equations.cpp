// The integer twins (namespace rwtacho::model::fixed, include/rwtacho/model/equations.hpp)
// against the double-precision model (namespace rwtacho::model), and the task's average speed
// against both: over 0..10000 rpm, P = 8..64, Ts = 0.01..1 s the fixed-point value agrees with the
// double to within its documented resolution (1 LSB = 2^-16 rpm or counts), rounding in the
// documented direction, and nothing overflows up to the core's configured limits.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/core/config.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/core/wide_math.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"
#include "test_support.hpp"

namespace fixed = rwtacho::model::fixed;
using rwtacho::fx::CountQ16;
using rwtacho::fx::RpmQ16;
using rwtacho::testing::Rng;

namespace {
constexpr double kLsb = 1.0 / 65536.0;
// double rounding of the reference value itself, far below one LSB
constexpr double kTolLsb = 1e-6;

const std::uint32_t kSamplePeriodsUs[] = {10'000U,  12'500U,  20'000U,  33'333U,  50'000U,  100'000U,  125'000U,
                                          199'999U, 250'000U, 333'333U, 500'000U, 777'777U, 1'000'000U};

double tsSec(std::uint32_t us) { return static_cast<double>(us) * 1e-6; }

/// fixed is floor(exact * 2^16): exact*2^16 - 1 < fixed <= exact*2^16 (within double precision)
void expectFloorOf(double exactUnits, std::int64_t fixedRaw) {
  const double scaled = exactUnits * 65536.0;
  const double tol = kTolLsb + scaled * 1e-15;
  CHECK_TRUE(static_cast<double>(fixedRaw) <= scaled + tol);
  CHECK_TRUE(static_cast<double>(fixedRaw) > scaled - 1.0 - tol);
}
/// fixed is ceil(exact * 2^16)
void expectCeilOf(double exactUnits, std::int64_t fixedRaw) {
  const double scaled = exactUnits * 65536.0;
  const double tol = kTolLsb + scaled * 1e-15;
  CHECK_TRUE(static_cast<double>(fixedRaw) >= scaled - tol);
  CHECK_TRUE(static_cast<double>(fixedRaw) < scaled + 1.0 + tol);
}
}  // namespace

TEST_GROUP(FixedVsDouble){};

TEST(FixedVsDouble, SpeedFromCountsAgreesWithMeasuredRpmWithinOneLsb) {
  std::uint32_t n = 0U;
  for (std::uint32_t pulses = 8U; pulses <= 64U; ++pulses) {
    for (const std::uint32_t ts : kSamplePeriodsUs) {
      const double maxCountPerPeriod = rwtacho::model::mcntExact(10'000.0, static_cast<int>(pulses), tsSec(ts));
      const std::uint32_t periodsList[] = {1U, 2U, 16U, 18U, 128U, 128U * 16U};
      for (const std::uint32_t periods : periodsList) {
        const auto maxSum = static_cast<std::uint64_t>(maxCountPerPeriod * periods);
        const std::uint64_t step = maxSum / 97U + 1U;
        for (std::uint64_t sum = 0U; sum <= maxSum; sum += step) {
          const RpmQ16 w = fixed::speedFromCountsQ16(sum, periods, pulses, ts);
          const double d =
              rwtacho::model::measuredRpm(static_cast<double>(sum) / periods, static_cast<int>(pulses), tsSec(ts));
          expectFloorOf(d, w.raw);
          CHECK_TRUE(w.raw <= 10'000 * 65536 + 1);
          ++n;
        }
      }
    }
  }
  CHECK_TRUE(n > 400'000U);
}

TEST(FixedVsDouble, McntExactAgreesWithTheModelWithinOneLsb) {
  Rng rng(0xF1C5D001U);
  for (std::uint32_t pulses = 8U; pulses <= 64U; ++pulses) {
    for (const std::uint32_t ts : kSamplePeriodsUs) {
      for (int i = 0; i < 300; ++i) {
        const auto raw =
            static_cast<std::int32_t>(i == 0 ? 0 : (i == 1 ? 10'000 * 65536 : rng.uniform(0U, 10'000U * 65536U)));
        const double rpm = static_cast<double>(raw) / 65536.0;
        const CountQ16 x = fixed::mcntExactQ16(RpmQ16{raw}, pulses, ts);
        expectFloorOf(rwtacho::model::mcntExact(rpm, static_cast<int>(pulses), tsSec(ts)), x.raw);
        // a tacho counts magnitude: -w gives the same count
        CHECK_EQUAL(x.raw, fixed::mcntExactQ16(RpmQ16{-raw}, pulses, ts).raw);
      }
    }
  }
}

TEST(FixedVsDouble, OneCountSpeedIsRoundedUpWithinOneLsb) {
  for (std::uint32_t pulses = 8U; pulses <= 64U; ++pulses) {
    for (const std::uint32_t ts : kSamplePeriodsUs) {
      expectCeilOf(rwtacho::model::oneCountRpm(static_cast<int>(pulses), tsSec(ts)),
                   fixed::oneCountRpmQ16(pulses, ts).raw);
    }
  }
  // Table 1: 33.33 rpm for P = 18, Ts = 0.1 s
  DOUBLES_EQUAL(33.3333, fixed::oneCountRpmQ16(18U, 100'000U).raw * kLsb, 1e-4);
}

TEST(FixedVsDouble, MisplacementAndItsSpeedErrorAreRoundedUpWithinOneLsb) {
  for (std::uint32_t pulses = 8U; pulses <= 64U; ++pulses) {
    for (std::uint32_t theta = 0U; theta < 360'000U / pulses; theta += 137U) {
      const double thetaDeg = theta / 1000.0;
      expectCeilOf(rwtacho::model::misplacementInSpacings(thetaDeg, static_cast<int>(pulses)),
                   static_cast<std::int64_t>(fixed::misplacementQ16(theta, pulses)));
      for (const std::uint32_t ts : kSamplePeriodsUs) {
        expectCeilOf(rwtacho::model::misplacementSpeedErrorRpm(thetaDeg, tsSec(ts)),
                     fixed::misplacementSpeedErrorQ16(theta, ts).raw);
      }
    }
  }
  // eq 31 worked example: theta_e = 1 deg, Ts = 0.1 s -> w_e = 3.33 rpm
  DOUBLES_EQUAL(3.3333, fixed::misplacementSpeedErrorQ16(1000U, 100'000U).raw * kLsb, 1e-4);
}

TEST(FixedVsDouble, CountBandEqualsTheModelsCountBand) {
  Rng rng(0xF1C5D002U);
  for (int i = 0; i < 100'000; ++i) {
    const std::uint64_t x = rng.uniform(0U, 20'000U * 65536U);
    const std::uint64_t e = rng.uniform(0U, 2U * 65536U);
    const fixed::CountBandU32 b = fixed::countBandQ16(x, 0U, e);
    const rwtacho::model::CountRange r = rwtacho::model::countBand(x * kLsb, e * kLsb);  // exact in double
    LONGS_EQUAL(r.lo, static_cast<std::int64_t>(b.lo));
    LONGS_EQUAL(r.hi, static_cast<std::int64_t>(b.hi));
  }
}

TEST(FixedVsDouble, FullRevolutionWindowAgreesWithEq32) {
  // eq 32: 33.33 rpm, Ts = 0.1 s, P = 18 (one count per sample) -> 18 samples
  UNSIGNED_LONGS_EQUAL(18U, fixed::samplesForFullRevolutionQ16(CountQ16::fromInt(1U), 18U));
  UNSIGNED_LONGS_EQUAL(UINT32_MAX, fixed::samplesForFullRevolutionQ16(CountQ16{0U}, 18U));
  Rng rng(0xF1C5D003U);
  for (int i = 0; i < 20'000; ++i) {
    const auto pulses = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
    const std::uint32_t ts = kSamplePeriodsUs[rng.uniform(0U, 12U)];
    const auto raw = static_cast<std::int32_t>(rng.uniform(65536U, 10'000U * 65536U));
    const double rpm = raw * kLsb;
    const std::uint32_t q = fixed::samplesForFullRevolutionQ16(fixed::mcntExactQ16(RpmQ16{raw}, pulses, ts), pulses);
    const std::int64_t d = rwtacho::model::samplesForFullRevolution(rpm, tsSec(ts));
    // x is rounded down by < 1 LSB, so the fixed window is never too short, and longer only by
    // that rounding: q <= ceil(360 / (6 w Ts) * x / (x - 1 LSB)) (+1 for the ceil of the double)
    const double x = rwtacho::model::mcntExact(rpm, static_cast<int>(pulses), tsSec(ts));
    const double stretched = 360.0 / (6.0 * rpm * tsSec(ts)) * x / (x - kLsb);
    CHECK_TRUE(static_cast<std::int64_t>(q) >= d);
    CHECK_TRUE(static_cast<double>(q) <= stretched + 1.0 + 1e-9);
  }
}

TEST(FixedVsDouble, NoOverflowAtTheConfiguredLimits) {
  namespace cfg = rwtacho::core::cfg;
  // every entry at kMaxRpm over 16 periods, P 256, Ts 2 s: 279 612 counts per period
  const std::uint32_t periods = std::uint32_t{cfg::kMaxWindow} * cfg::kMaxPeriodsPerSample;
  const std::uint64_t sum = std::uint64_t{periods} * 279'612U;
  const RpmQ16 w = fixed::speedFromCountsQ16(sum, periods, cfg::kMaxPulsesPerRev, cfg::kMaxSamplePeriodUs);
  CHECK_TRUE(w.raw > 0);
  expectFloorOf(rwtacho::model::measuredRpm(static_cast<double>(sum) / periods, 256, 2.0), w.raw);
  // the largest window sum the core can hold (the plausibility limit with a tick Ts/2 late,
  // 419 418 per period, 49 150 rpm) saturates instead of wrapping
  const std::uint64_t capacity = std::uint64_t{periods} * cfg::kMaxCountsPerPeriod;
  UNSIGNED_LONGS_EQUAL(419'418U, cfg::kMaxCountsPerPeriod);
  LONGS_EQUAL(rwtacho::fx::kRpmQ16Max,
              fixed::speedFromCountsQ16(capacity, periods, cfg::kMaxPulsesPerRev, cfg::kMaxSamplePeriodUs).raw);
  // the 64-bit eq 9 holds the whole range: 32 767 rpm, P 256, Ts 2 s = 279 611.73 counts
  const std::uint64_t wide = fixed::mcntExactQ16Wide(RpmQ16::fromInt(32'767), 256U, 2'000'000U);
  UNSIGNED_LONGS_EQUAL(279'611U, static_cast<std::uint32_t>(wide >> 16U));
  CHECK_TRUE(wide == (32'767ULL * 65536ULL * 256ULL * 2'000'000ULL) / 60'000'000ULL);
  // mcnt of the largest magnitudes saturates instead of wrapping
  CHECK_EQUAL(UINT32_MAX, fixed::mcntExactQ16(RpmQ16{INT32_MIN}, 256U, 2'000'000U).raw);
  CHECK_EQUAL(UINT32_MAX, fixed::mcntExactQ16(RpmQ16{INT32_MAX}, 256U, 2'000'000U).raw);
  // a speed beyond Q15.16 saturates: 1 count in 1 ms at P = 1 is 60000 rpm
  LONGS_EQUAL(rwtacho::fx::kRpmQ16Max, fixed::speedFromCountsQ16(1U, 1U, 1U, 1'000U).raw);
  LONGS_EQUAL(rwtacho::fx::kRpmQ16Max, fixed::speedFromCountsQ16(UINT64_MAX, 1U, 1U, 1'000U).raw);
  LONGS_EQUAL(0, fixed::speedFromCountsQ16(5U, 0U, 18U, 100'000U).raw);  // no periods: no speed
}

TEST(FixedVsDouble, TaskAverageSpeedAgreesWithTheModelAndEq16) {
  // An ideal tacho through the whole task: the average speed is the model's w_M of the window's
  // mean count to 1 LSB, and within eq 16's resolution w_M,1CNT / Navg of the true speed.
  Rng rng(0xF1C5D004U);
  for (int i = 0; i < 400; ++i) {
    rwtacho::core::TachoConfig c = rwtacho::core::defaultConfig();
    c.pulsesPerRev = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
    c.samplePeriodUs = kSamplePeriodsUs[rng.uniform(0U, 12U)];
    c.windowSamples = static_cast<std::uint16_t>(rng.uniform(1U, 128U));
    c.tachoModel = rwtacho::core::TachoModel::Ideal;
    c.maxRpm = 10'000U;
    rwtacho::core::SpeedTask<> task;
    CHECK_TRUE(task.configure(c) == rwtacho::core::ConfigError::Ok);
    const double rpm = static_cast<double>(rng.uniform(0U, 10'000'000U)) / 1000.0;
    static std::int64_t counts[160];
    const std::size_t samples = c.windowSamples + 10U;
    rwtacho::model::forwardCounts(rwtacho::model::PulseGeometry::ideal(static_cast<int>(c.pulsesPerRev)),
                                  static_cast<double>(rng.uniform(0U, 359U)), rpm, tsSec(c.samplePeriodUs), counts,
                                  samples);
    std::uint32_t raw = static_cast<std::uint32_t>(rng.next());
    (void)task.step(rwtacho::core::TickSample{1U, raw, true});
    for (std::size_t n = 0U; n < samples; ++n) {
      raw += static_cast<std::uint32_t>(counts[n]);
      (void)task.step(rwtacho::core::TickSample{static_cast<std::uint32_t>(n + 2U), raw, true});
    }
    const rwtacho::core::TachoTelemetry& t = task.telemetry();
    std::int64_t s = 0;
    for (std::size_t n = samples - c.windowSamples; n < samples; ++n) {
      s += counts[n];
    }
    const double meanCount = static_cast<double>(s) / c.windowSamples;
    expectFloorOf(rwtacho::model::measuredRpm(meanCount, static_cast<int>(c.pulsesPerRev), tsSec(c.samplePeriodUs)),
                  t.avgSpeedRpmQ16);
    expectFloorOf(meanCount, t.avgCountQ16);
    const double res = rwtacho::model::averageResolutionRpm(static_cast<int>(c.pulsesPerRev), tsSec(c.samplePeriodUs),
                                                            c.windowSamples);
    const double err = t.avgSpeedRpmQ16 * kLsb - rpm;
    CHECK_TRUE(err < res + 1e-6 && -err < res + kLsb + 1e-6);
    CHECK_FALSE((t.status & (rwtacho::core::status::kBandLow | rwtacho::core::status::kBandHigh)) != 0U);
  }
}

TEST_GROUP(SpeedFromCountsExact){};

// speedFromCountsQ16 is floor(sum 60e6 2^16 / (periods P Ts)), saturated, on both sides of the
// sum (4.69e6 counts) where it switches from one 64-bit division to two: the reference is the
// 128-bit quotient of wide::mulDivFloor, not the function's own arithmetic.
TEST(SpeedFromCountsExact, EqualsTheExactQuotientOnBothSidesOfTheOneDivisionLimit) {
  namespace wide = rwtacho::core::wide;
  Rng rng(0x5FEEDU);
  const std::uint64_t limit = ((std::uint64_t{1} << 48U) - 1U) / fixed::kMicrosPerMinute;  // last sum on one division
  std::uint32_t saturated = 0U;
  std::uint32_t exact = 0U;
  for (std::uint32_t i = 0U; i < 20'000U; ++i) {
    const auto pulses = static_cast<std::uint32_t>(rng.uniform(1U, 256U));
    const auto ts = static_cast<std::uint32_t>(rng.uniform(1'000U, 2'000'000U));
    const auto periods = static_cast<std::uint32_t>(rng.uniform(1U, 2'048U));
    const std::uint64_t sum =
        (i % 2U == 0U) ? rng.uniform(limit - 1'000U, limit + 1'000U) : rng.uniform(0U, fixed::kMaxSumCounts);
    const std::uint64_t den = std::uint64_t{periods} * pulses * ts;
    const std::uint64_t q = wide::mulDivFloor(sum * fixed::kMicrosPerMinute, std::uint64_t{1} << 16U, den);
    const std::int32_t expected = q > static_cast<std::uint64_t>(INT32_MAX) ? INT32_MAX : static_cast<std::int32_t>(q);
    LONGS_EQUAL(expected, fixed::speedFromCountsQ16(sum, periods, pulses, ts).raw);
    (expected == INT32_MAX ? saturated : exact) += 1U;
  }
  CHECK_TRUE(saturated > 1'000U && exact > 1'000U);  // both outcomes drawn
}
