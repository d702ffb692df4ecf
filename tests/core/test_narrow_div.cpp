// fx::divU64 (include/rwtacho/model/narrow_div.hpp): the 32-bit divide when both operands fit,
// the 64-bit one otherwise; either way exactly n / d.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/model/narrow_div.hpp"
#include "test_support.hpp"

using rwtacho::fx::divU64;

TEST_GROUP(NarrowDiv){};

TEST(NarrowDiv, WorkedExamples) {
  CHECK_EQUAL(10'922U, divU64(3U << 16U, 18U));
  CHECK_EQUAL(366'503'875'925ULL, divU64(std::uint64_t{1} << 40U, 3U));
  CHECK_EQUAL(0U, divU64(5U, std::uint64_t{1} << 32U));  // a divisor above 32 bits: the 64-bit path
}

TEST(NarrowDiv, EqualsTheSixtyFourBitDivisionAtTheWordBoundaries) {
  const std::uint64_t edges[] = {0U,
                                 1U,
                                 2U,
                                 0x7FFFFFFFU,
                                 0xFFFFFFFEU,
                                 0xFFFFFFFFU,
                                 0x100000000ULL,
                                 0x100000001ULL,
                                 0x1FFFFFFFFULL,
                                 0xFFFFFFFF00000000ULL,
                                 UINT64_MAX - 1U,
                                 UINT64_MAX};
  for (const std::uint64_t n : edges) {
    for (const std::uint64_t d : edges) {
      if (d != 0U) {
        CHECK_EQUAL(n / d, divU64(n, d));
      }
    }
  }
}

TEST(NarrowDiv, EqualsTheSixtyFourBitDivisionOnRandomOperands) {
  rwtacho::testing::Rng rng(0xD1F64ULL);
  for (std::uint32_t i = 0U; i < 20'000U; ++i) {
    // operand widths 1..64 bits each, so both paths and every mix are drawn
    const std::uint64_t n = rng.next() >> rng.uniform(0U, 63U);
    const std::uint64_t d = (rng.next() >> rng.uniform(0U, 63U)) | 1U;
    CHECK_EQUAL(n / d, divU64(n, d));
  }
}
