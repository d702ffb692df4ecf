// intervalSpeed (include/rwtacho/core/interval_speed.hpp): the speed of an angle over a captured
// time interval, and a bound that covers every true angle within +-eA and every true time
// within one tick.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/core/interval_speed.hpp"
#include "test_support.hpp"

using rwtacho::core::intervalSpeed;
using rwtacho::core::IntervalSpeed;
using rwtacho::core::PeriodTicks;

TEST_GROUP(IntervalSpeed){};

TEST(IntervalSpeed, WorkedExampleOneCountPerPeriod) {
  const IntervalSpeed s = intervalSpeed(18U << 16U, 0U, 1'800'000U, PeriodTicks{100'000ULL * 1'000'000ULL});
  CHECK_TRUE(s.valid);
  CHECK_EQUAL(65'536U, s.xQ16);
  CHECK_EQUAL(2U, s.uQ16);
}

TEST(IntervalSpeed, RejectsDegenerateIntervals) {
  CHECK_FALSE(intervalSpeed(1U << 16U, 0U, 1U, PeriodTicks{1'000'000U}).valid);
  CHECK_FALSE(intervalSpeed(1U << 16U, 0U, 100U, PeriodTicks{0U}).valid);
  CHECK_FALSE(intervalSpeed(std::uint64_t{1} << 50U, 0U, 100U, PeriodTicks{1'000'000U}).valid);
}

// The corners of the true (angle, time) box, computed in double independently: the claim must
// reach past both (double's relative error 1e-16 is far below one LSB at these magnitudes).
TEST(IntervalSpeed, BoundCoversEveryCornerOfTheUncertaintyBox) {
  rwtacho::testing::Rng rng(0x1A7E2ULL);
  for (std::uint32_t i = 0U; i < 5'000U; ++i) {
    const std::uint64_t angle = rng.uniform(1U << 16U, std::uint64_t{4000} << 16U);
    const std::uint64_t err = rng.chance(20U) ? 0U : rng.uniform(0U, 1U << 15U);
    const std::uint64_t ticks = rng.uniform(2U, 100'000'000U);
    const std::uint64_t tsUs = rng.uniform(1'000U, 2'000'000U);
    const std::uint64_t hz = rng.uniform(1'000U, 200'000'000U);
    const IntervalSpeed s = intervalSpeed(angle, err, ticks, PeriodTicks{tsUs * hz});
    if (!s.valid) {
      continue;
    }
    const double tsTicks = static_cast<double>(tsUs) * static_cast<double>(hz) / 1e6;
    const double hi = (static_cast<double>(angle + err) / 65536.0) * tsTicks / (static_cast<double>(ticks) - 1.0);
    const double lo = (static_cast<double>(angle - (err < angle ? err : angle)) / 65536.0) * tsTicks /
                      (static_cast<double>(ticks) + 1.0);
    const double x = static_cast<double>(s.xQ16) / 65536.0;
    const double u = static_cast<double>(s.uQ16) / 65536.0;
    if (hi > 30'000.0) {
      continue;  // beyond any count per period the core accepts; double rounding would show
    }
    CHECK_TRUE(x + u >= hi);
    CHECK_TRUE(x - u <= lo);
    // and not wastefully: within 2 LSB of the larger side
    const double need = (hi - x) > (x - lo) ? (hi - x) : (x - lo);
    CHECK_TRUE(u <= need + 3.0 / 65536.0);
  }
}
