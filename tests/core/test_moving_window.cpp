// MovingWindow (include/rwtacho/core/moving_average.hpp): running sums against a brute-force
// recomputation. That push() is O(1) (does not grow with the window length) is asserted on
// instruction counts by the ctest bench_instructions_flat_in_window (tests/bench).
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/core/moving_average.hpp"
#include "test_support.hpp"

using rwtacho::core::MovingWindow;
using rwtacho::testing::Rng;

namespace {

struct Pushed {
  std::uint32_t count;
  std::uint16_t periods;
};

// One history for every capacity (static: 32 KiB, not on a Cortex-M0 stack; one per template
// instantiation would be 128 KiB of the M0 image's 256 KiB of RAM).
Pushed gHistory[4096];

template <std::uint16_t Capacity>
void runAgainstBruteForce(std::uint64_t seed, std::uint32_t operations) {
  Rng rng(seed);
  MovingWindow<Capacity> w;
  Pushed* const history = gHistory;
  std::uint32_t n = 0U;  // pushes since the last reset
  std::uint16_t length = Capacity;
  w.reset(length);
  for (std::uint32_t op = 0U; op < operations; ++op) {
    if (rng.chance(2U) || n >= 4096U) {
      length = static_cast<std::uint16_t>(rng.uniform(0U, Capacity + 3U));  // out of range too
      w.reset(length);
      n = 0U;
      const std::uint16_t expectLength = length < 1U ? 1U : (length > Capacity ? Capacity : length);
      UNSIGNED_LONGS_EQUAL(expectLength, w.length());
      UNSIGNED_LONGS_EQUAL(0U, w.fill());
      UNSIGNED_LONGS_EQUAL(0U, w.sumCounts());
      UNSIGNED_LONGS_EQUAL(0U, w.sumPeriods());
      length = expectLength;
      continue;
    }
    // counts up to the core's per-sample maximum, periods 1..16
    const Pushed p{static_cast<std::uint32_t>(rng.chance(5U) ? 279'612U * 16U : rng.uniform(0U, 5000U)),
                   static_cast<std::uint16_t>(rng.chance(90U) ? 1U : rng.uniform(1U, 16U))};
    w.push(p.count, p.periods);
    history[n] = p;
    ++n;
    const std::uint32_t inWindow = n < length ? n : length;
    std::uint64_t sumC = 0U;
    std::uint32_t sumP = 0U;
    for (std::uint32_t i = n - inWindow; i < n; ++i) {
      sumC += history[i].count;
      sumP += history[i].periods;
    }
    UNSIGNED_LONGS_EQUAL(inWindow, w.fill());
    CHECK_EQUAL(inWindow == length, w.full());
    CHECK_EQUAL(sumC, w.sumCounts());
    UNSIGNED_LONGS_EQUAL(sumP, w.sumPeriods());
  }
}

}  // namespace

TEST_GROUP(MovingWindow){};

TEST(MovingWindow, RunningSumEqualsBruteForceUnderRandomPushesAndLengthChanges) {
  runAgainstBruteForce<128>(0x5EED0001U, 20'000U);
}

TEST(MovingWindow, RunningSumEqualsBruteForceForSmallCapacities) {
  runAgainstBruteForce<1>(0x5EED0002U, 2'000U);
  runAgainstBruteForce<2>(0x5EED0003U, 2'000U);
  runAgainstBruteForce<7>(0x5EED0004U, 5'000U);
}

TEST(MovingWindow, LengthIsClampedToOneAndCapacity) {
  MovingWindow<18> w;
  w.reset(0U);
  UNSIGNED_LONGS_EQUAL(1U, w.length());
  w.reset(19U);
  UNSIGNED_LONGS_EQUAL(18U, w.length());
  w.reset(5U);
  UNSIGNED_LONGS_EQUAL(5U, w.length());
}

TEST(MovingWindow, LengthOneHoldsOnlyTheLastEntry) {
  MovingWindow<4> w;
  w.reset(1U);
  w.push(10U, 1U);
  w.push(20U, 2U);
  CHECK_TRUE(w.full());
  UNSIGNED_LONGS_EQUAL(1U, w.fill());
  UNSIGNED_LONGS_EQUAL(20U, w.sumCounts());
  UNSIGNED_LONGS_EQUAL(2U, w.sumPeriods());
}

TEST(MovingWindow, SumIsOverPeriodsNotEntries) {
  // A late task's entry spanning 3 periods weighs 3 periods: 2+2+6 counts over 1+1+3 periods is
  // 2 counts per period, not the mean of entries (3.33).
  MovingWindow<3> w;
  w.reset(3U);
  w.push(2U, 1U);
  w.push(2U, 1U);
  w.push(6U, 3U);
  UNSIGNED_LONGS_EQUAL(10U, w.sumCounts());
  UNSIGNED_LONGS_EQUAL(5U, w.sumPeriods());
}
