// The 64-bit fast path of wide::mulDivFloor / mulDivCeil (include/rwtacho/core/wide_math.hpp):
// wide::mul64 and both mulDivs against the 128-bit reference wide::div(wide::mul(a, b), d), at
// the word boundaries and on random operand widths.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/core/wide_math.hpp"
#include "test_support.hpp"

namespace wide = rwtacho::core::wide;

namespace {
std::uint64_t refFloor(std::uint64_t a, std::uint64_t b, std::uint64_t d) { return wide::div(wide::mul(a, b), d).q; }

std::uint64_t refCeil(std::uint64_t a, std::uint64_t b, std::uint64_t d) {
  const wide::DivResult r = wide::div(wide::mul(a, b), d);
  if (r.saturated) {
    return UINT64_MAX;
  }
  return (r.r != 0U && r.q != UINT64_MAX) ? r.q + 1U : r.q;
}

void checkAll(std::uint64_t a, std::uint64_t b, std::uint64_t d) {
  const wide::U128 m = wide::mul(a, b);
  std::uint64_t p = 0U;
  const bool fits = wide::mul64(a, b, p);
  CHECK_EQUAL(m.hi == 0U, fits);
  if (fits) {
    CHECK_EQUAL(m.lo, p);
  }
  CHECK_EQUAL(refFloor(a, b, d), wide::mulDivFloor(a, b, d));
  CHECK_EQUAL(refCeil(a, b, d), wide::mulDivCeil(a, b, d));
}
}  // namespace

TEST_GROUP(WideFastPath){};

TEST(WideFastPath, WorkedExamples) {
  std::uint64_t p = 0U;
  CHECK_TRUE(wide::mul64(std::uint64_t{1} << 40U, 1U << 23U, p));  // 2^63: fits
  CHECK_EQUAL(std::uint64_t{1} << 63U, p);
  CHECK_FALSE(wide::mul64(std::uint64_t{1} << 40U, 1U << 24U, p));  // 2^64: does not
  CHECK_FALSE(wide::mul64(std::uint64_t{1} << 32U, std::uint64_t{1} << 32U, p));
  CHECK_TRUE(wide::mul64(0xFFFFFFFFU, 0xFFFFFFFFU, p));
  CHECK_EQUAL(0xFFFFFFFE00000001ULL, p);
  CHECK_TRUE(wide::mul64(UINT64_MAX, 1U, p));
  CHECK_EQUAL(UINT64_MAX, p);
  // the two partial products summed: (2^32 + 1)(2^32 - 1) = 2^64 - 1 fits, (2^33 - 1)(2^31 + 1)
  // = 2^64 + 2^33 - 2^31 - 1 does not (the high product fits in 32 bits, the sum carries)
  CHECK_TRUE(wide::mul64((std::uint64_t{1} << 32U) + 1U, 0xFFFFFFFFU, p));
  CHECK_EQUAL(UINT64_MAX, p);
  CHECK_FALSE(wide::mul64((std::uint64_t{1} << 33U) - 1U, (1U << 31U) + 1U, p));
}

TEST(WideFastPath, WordBoundaries) {
  const std::uint64_t edges[] = {0U,
                                 1U,
                                 2U,
                                 3U,
                                 0xFFFFU,
                                 0x10000U,
                                 0xFFFFFFFFU,
                                 0x100000000ULL,
                                 0x100000001ULL,
                                 0x1FFFFFFFFULL,
                                 0xFFFFFFFFFFFFULL,
                                 0x7FFFFFFFFFFFFFFFULL,
                                 0x8000000000000000ULL,
                                 UINT64_MAX - 1U,
                                 UINT64_MAX};
  for (const std::uint64_t a : edges) {
    for (const std::uint64_t b : edges) {
      for (const std::uint64_t d : edges) {
        checkAll(a, b, d);
      }
    }
  }
}

TEST(WideFastPath, RandomOperandWidths) {
  rwtacho::testing::Rng rng(0xFA57ULL);
  for (std::uint32_t i = 0U; i < 20'000U; ++i) {
    const std::uint64_t a = rng.next() >> rng.uniform(0U, 63U);
    const std::uint64_t b = rng.next() >> rng.uniform(0U, 63U);
    const std::uint64_t d = rng.next() >> rng.uniform(0U, 63U);
    checkAll(a, b, d);
  }
}

// The 128-bit path starts past the quotient's leading zero bits: q d + r == n and r < d, with
// n.hi from 1 bit to just below d (every skip from 0 to 62), checked by multiplying back.
TEST(WideFastPath, LongDivisionFromTheQuotientsFirstBit) {
  rwtacho::testing::Rng rng(0xD1DULL);
  for (std::uint32_t i = 0U; i < 20'000U; ++i) {
    const std::uint64_t d = (rng.next() >> rng.uniform(0U, 62U)) | 2U;
    const std::uint64_t hi = (rng.next() >> rng.uniform(0U, 63U)) % d;
    const wide::U128 n{hi == 0U ? 1U : hi, rng.next()};
    const wide::DivResult r = wide::div(n, d);
    CHECK_FALSE(r.saturated);
    CHECK_TRUE(r.r < d);
    const wide::U128 qd = wide::mul(r.q, d);
    const std::uint64_t lo = qd.lo + r.r;
    CHECK_EQUAL(n.lo, lo);
    CHECK_EQUAL(n.hi, qd.hi + (lo < qd.lo ? 1U : 0U));
  }
}

// bitLength against its definition: x < 2^n and (n == 0 or x >= 2^(n - 1)), for 0, every power
// of two and its neighbours, and random widths.
TEST(WideFastPath, BitLength) {
  CHECK_EQUAL(0U, wide::bitLength(0U));
  CHECK_EQUAL(64U, wide::bitLength(UINT64_MAX));
  rwtacho::testing::Rng rng(0xB17ULL);
  for (std::uint32_t i = 0U; i < 4'000U; ++i) {
    const std::uint32_t k = i % 64U;
    const std::uint64_t pick = i / 64U;
    std::uint64_t x = rng.next() >> rng.uniform(0U, 63U);
    if (pick == 0U) {
      x = std::uint64_t{1} << k;
    } else if (pick == 1U) {
      x = (std::uint64_t{1} << k) - 1U;
    } else if (pick == 2U) {
      x = (std::uint64_t{1} << k) + 1U;
    }
    const std::uint32_t n = wide::bitLength(x);
    CHECK_TRUE(n <= 64U);
    CHECK_TRUE(n == 64U || x < (std::uint64_t{1} << n));
    CHECK_TRUE(n == 0U || x >= (std::uint64_t{1} << (n - 1U)));
  }
}

// mulShrCeil is mulDivCeil by a power of two, bit for bit: the product's low bits decide the
// rounding where it fits in 64 bits, the 128-bit path where it does not (every shift 0..63).
TEST(WideFastPath, ShiftForAPowerOfTwoDivisor) {
  rwtacho::testing::Rng rng(0x5B1FULL);
  for (std::uint32_t i = 0U; i < 20'000U; ++i) {
    const std::uint64_t a = rng.next() >> rng.uniform(0U, 63U);
    const std::uint64_t b = rng.next() >> rng.uniform(0U, 63U);
    const auto s = static_cast<std::uint32_t>(rng.uniform(0U, 63U));
    const std::uint64_t want = wide::mulDivCeil(a, b, std::uint64_t{1} << s);
    const std::uint64_t got = wide::mulShrCeil(a, b, s);
    if (got != want) {
      FAIL("mulShrCeil differs from mulDivCeil");
    }
  }
  UNSIGNED_LONGS_EQUAL(2U, wide::mulShrCeil(3U, 1U << 16U, 17U));  // 1.5 -> 2
  UNSIGNED_LONGS_EQUAL(1U, wide::mulShrCeil(1U, 1U << 16U, 16U));  // exactly 1
  CHECK_TRUE(wide::mulShrCeil(UINT64_MAX, UINT64_MAX, 0U) == UINT64_MAX);
}
