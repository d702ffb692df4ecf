// MovingAverageEstimator (include/rwtacho/core/estimator.hpp).
//
// The claim under test: for a window of W samples spanning p periods, the window's count sum S
// satisfies |S/p - xbar| < (1 + e)/p, where xbar is the true mean counts per period over the
// window (from the exact angle the wheel turned) and e = 2 theta_e P / 360, whatever the
// misplacement pattern (|d_k| <= theta_e), the phase and the speed profile. The estimator's
// Reference must then cover the truth: |xQ16 - xbar| <= uQ16.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/core/estimator.hpp"
#include "rwtacho/model/equations.hpp"
#include "test_support.hpp"

using rwtacho::core::EstimatorConfig;
using rwtacho::core::MovingAverageEstimator;
using rwtacho::core::Reference;
using rwtacho::testing::Rng;
using rwtacho::testing::Wheel;

namespace {
constexpr std::int64_t kRev = rwtacho::testing::kNdegPerRev;

struct Stats {
  std::uint32_t checked = 0U;
  double worstRatio = 0.0;  // max |S - p xbar| / (1 + e), must stay < 1
};

void runRandomWheel(Rng& rng, Stats& stats, bool ramps) {
  const auto pulses = static_cast<std::uint32_t>(rng.uniform(8U, 64U));
  const auto tsUs = static_cast<std::uint32_t>(rng.uniform(10'000U, 1'000'000U));
  // theta_e up to just below one spacing (beyond 180/P the bound still holds, eq 20 does not)
  const std::uint32_t maxTheta = rng.chance(80U) ? 180'000U / pulses : 360'000U / pulses - 1U;
  const auto thetaE = static_cast<std::uint32_t>(rng.uniform(0U, maxTheta));
  std::int64_t offsets[64];
  rwtacho::testing::randomOffsets(rng, pulses, thetaE, offsets);
  const std::int64_t maxRate = rwtacho::testing::ndegPerPeriod(10'000U, tsUs);
  const std::int64_t rate = rng.chance(10U) ? 0 : rng.uniformSigned(0, maxRate);
  Wheel wheel(pulses, offsets, rng.uniformSigned(0, kRev - 1), rate);
  const std::int64_t accelMax = ramps ? rwtacho::testing::ndegPerPeriodSq(rng.uniform(1U, 2000U), tsUs) : 0;

  const auto window = static_cast<std::uint16_t>(rng.uniform(1U, 128U));
  MovingAverageEstimator<128> est;
  const std::uint64_t eQ16 = rwtacho::model::fixed::misplacementQ16(thetaE, pulses);
  est.configure(EstimatorConfig{window, eQ16, 0U, window});

  // angle at the start of each window entry, to know the true extent of the window
  static std::int64_t phiAt[128 + 64];
  const std::uint32_t samples = window + static_cast<std::uint32_t>(rng.uniform(1U, 40U));
  phiAt[0] = wheel.phi();
  for (std::uint32_t n = 1U; n <= samples; ++n) {
    const std::int64_t accel = wheel.clampAccel(rng.uniformSigned(-accelMax, accelMax), maxRate);
    const std::int64_t c = wheel.turn(accel);
    phiAt[n] = wheel.phi();
    est.update(static_cast<std::uint32_t>(c), 1U);
    const Reference ref = est.reference();
    CHECK_EQUAL(n >= window, ref.valid);
    if (!ref.valid) {
      continue;
    }
    const std::int64_t p = window;
    const std::int64_t dPhi = phiAt[n] - phiAt[n - window];
    const auto s = static_cast<std::int64_t>(est.sumCounts());
    UNSIGNED_LONGS_EQUAL(window, est.sumPeriods());
    // exact: |S - p xbar| < 1 + e  <=>  |S*360e9 - dPhi*P| < 360e9 + 2 theta_e[ndeg] P
    const std::int64_t lhs = s * kRev - dPhi * static_cast<std::int64_t>(pulses);
    const std::int64_t rhs =
        kRev + 2 * static_cast<std::int64_t>(thetaE) * 1'000'000 * static_cast<std::int64_t>(pulses);
    const std::int64_t absLhs = lhs < 0 ? -lhs : lhs;
    CHECK_TRUE(absLhs < rhs);
    const double ratio = static_cast<double>(absLhs) / static_cast<double>(rhs);
    stats.worstRatio = ratio > stats.worstRatio ? ratio : stats.worstRatio;
    // the Reference covers the truth: |xQ16 - xbar| <= uQ16, xbar = dPhi P / (p 360e9)
    const std::int64_t xbarNum = dPhi * static_cast<std::int64_t>(pulses);
    // exact: xbar*2^16 lies in [lo, lo+1) with lo computed from quotient and remainder
    const std::int64_t den = p * kRev;
    const std::int64_t q = xbarNum / den;
    const std::int64_t r = xbarNum % den;  // < den <= 128 * 360e9 = 4.6e13; r * 2^16 < 3.1e18
    const std::int64_t loQ16 = q * 65536 + (r * 65536) / den;
    const bool exactQ16 = (r * 65536) % den == 0;
    const auto x = static_cast<std::int64_t>(ref.xQ16);
    const auto u = static_cast<std::int64_t>(ref.uQ16);
    // xbar <= x + u  <=>  lo (+1 if inexact) <= x + u ; xbar >= x - u <=> lo >= x - u
    CHECK_TRUE(loQ16 + (exactQ16 ? 0 : 1) <= x + u);
    CHECK_TRUE(loQ16 >= x - u);
    ++stats.checked;
  }
}
}  // namespace

TEST_GROUP(MovingAverageEstimator){};

TEST(MovingAverageEstimator, ReferenceInvalidUntilMinSamples) {
  MovingAverageEstimator<16> est;
  est.configure(EstimatorConfig{8U, 0U, 0U, 8U});
  for (int i = 0; i < 7; ++i) {
    est.update(3U, 1U);
    CHECK_FALSE(est.reference().valid);
  }
  est.update(3U, 1U);
  const Reference r = est.reference();
  CHECK_TRUE(r.valid);
  UNSIGNED_LONGS_EQUAL(3U * 65536U, r.xQ16);  // 24 counts over 8 periods
  UNSIGNED_LONGS_EQUAL(8U, r.lagPeriods);
  est.restart();
  CHECK_FALSE(est.reference().valid);
  UNSIGNED_LONGS_EQUAL(0U, est.fill());
}

TEST(MovingAverageEstimator, UncertaintyIsOnePlusEOverPeriodsRoundedUp) {
  // W = 18, theta_e = 1 deg, P = 18: e = 0.1, u = 1.1/18 counts per period = 0.0611.
  MovingAverageEstimator<128> est;
  const std::uint64_t e = rwtacho::model::fixed::misplacementQ16(1000U, 18U);
  est.configure(EstimatorConfig{18U, e, 7U, 18U});
  for (int i = 0; i < 18; ++i) {
    est.update(1U, 1U);
  }
  const Reference r = est.reference();
  const double u = static_cast<double>(r.uQ16) / 65536.0;
  DOUBLES_EQUAL(1.1 / 18.0, u, 3.0 / 65536.0);
  CHECK_TRUE(u >= 1.1 / 18.0);  // a bound: never rounded down
  UNSIGNED_LONGS_EQUAL(7U, r.aQ16);
}

TEST(MovingAverageEstimator, AverageUncertaintyBoundHoldsForRandomMisplacementConstantSpeed) {
  Rng rng(0xE57A7E01U);
  Stats stats;
  for (int wheel = 0; wheel < 1500; ++wheel) {
    runRandomWheel(rng, stats, false);
  }
  CHECK_TRUE(stats.checked > 20'000U);
  // not vacuous: the worst case comes close to the bound (it is tight)
  CHECK_TRUE(stats.worstRatio > 0.8);
}

TEST(MovingAverageEstimator, AverageUncertaintyBoundHoldsForRandomMisplacementRamps) {
  Rng rng(0xE57A7E02U);
  Stats stats;
  for (int wheel = 0; wheel < 1500; ++wheel) {
    runRandomWheel(rng, stats, true);
  }
  CHECK_TRUE(stats.checked > 20'000U);
  CHECK_TRUE(stats.worstRatio > 0.8);
}
