// wide::mul / div / mulDiv (include/rwtacho/core/wide_math.hpp): 128-bit intermediates in
// portable 64-bit code.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/core/wide_math.hpp"
#include "test_support.hpp"

namespace wide = rwtacho::core::wide;

TEST_GROUP(WideMath){};

TEST(WideMath, WorkedExamples) {
  CHECK_EQUAL(21'845U, wide::mulDivFloor(1U << 16U, 10'000U, 30'000U));
  CHECK_EQUAL(21'846U, wide::mulDivCeil(1U << 16U, 10'000U, 30'000U));
  CHECK_EQUAL(7U, wide::mulDivCeil(7U, 1U, 1U));  // exact: no rounding up
  // (2^64 - 1)^2 = 2^128 - 2^65 + 1
  const wide::U128 m = wide::mul(UINT64_MAX, UINT64_MAX);
  CHECK_EQUAL(0xFFFFFFFFFFFFFFFEULL, m.hi);
  CHECK_EQUAL(1U, m.lo);
  // 2^40 * 2^40 / 2^30 = 2^50: needs the 128-bit intermediate
  CHECK_EQUAL(std::uint64_t{1} << 50U, wide::mulDivFloor(std::uint64_t{1} << 40U, std::uint64_t{1} << 40U, 1U << 30U));
}

TEST(WideMath, SaturatesWhenTheQuotientDoesNotFit) {
  CHECK_EQUAL(UINT64_MAX, wide::mulDivFloor(UINT64_MAX, 2U, 1U));
  CHECK_EQUAL(UINT64_MAX, wide::mulDivCeil(UINT64_MAX, 2U, 1U));
  CHECK_EQUAL(UINT64_MAX, wide::mulDivFloor(5U, 5U, 0U));
  CHECK_TRUE(wide::div(wide::U128{3U, 0U}, 3U).saturated);
}

// q = floor(a b / d) means q d <= a b < (q + 1) d: checked with the 128-bit product itself,
// whose low and high words are checked against 32-bit factors (exact in 64 bits).
TEST(WideMath, QuotientAndRemainderAreExactOnRandomOperands) {
  rwtacho::testing::Rng rng(0x128ULL);
  for (std::uint32_t i = 0U; i < 20'000U; ++i) {
    const std::uint64_t a32 = rng.next() >> 32U;
    const std::uint64_t b32 = rng.next() >> 32U;
    const wide::U128 small = wide::mul(a32, b32);
    CHECK_EQUAL(0U, small.hi);
    CHECK_EQUAL(a32 * b32, small.lo);
    const std::uint64_t a = rng.next() >> rng.uniform(0U, 40U);
    const std::uint64_t b = rng.next() >> rng.uniform(0U, 40U);
    const std::uint64_t d = (rng.next() >> rng.uniform(0U, 40U)) | 1U;
    const wide::DivResult r = wide::div(wide::mul(a, b), d);
    if (r.saturated) {
      CHECK_TRUE(wide::mul(a, b).hi >= d);
      continue;
    }
    CHECK_TRUE(r.r < d);
    // q d + r == a b
    const wide::U128 qd = wide::mul(r.q, d);
    const std::uint64_t lo = qd.lo + r.r;
    const std::uint64_t hi = qd.hi + (lo < qd.lo ? 1U : 0U);
    const wide::U128 ab = wide::mul(a, b);
    CHECK_EQUAL(ab.hi, hi);
    CHECK_EQUAL(ab.lo, lo);
  }
}
