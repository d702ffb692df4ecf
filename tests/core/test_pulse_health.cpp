// classifyInterval and its limits (include/rwtacho/core/pulse_health.hpp).
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "rwtacho/core/pulse_health.hpp"

using rwtacho::core::classifyInterval;
using rwtacho::core::learnedLimits;
using rwtacho::core::PulseFault;
using rwtacho::core::RatioLimits;
using rwtacho::core::structuralLimits;

TEST_GROUP(PulseHealth){};

// e = 0.1 (P 18, 1 deg), margin 0.25: healthy ratios (0.9/1.1 .. 1.1/0.9) pass; a merged gap
// (dead pulse, ratio ~2) and a split one (doubled pulse, ratio ~0.5) do not.
TEST(PulseHealth, StructuralLimitsSeparateFaultsFromMisplacement) {
  const RatioLimits l = structuralLimits(65'536U, 6'554U, 16'384U);
  CHECK_TRUE(l.loQ16 < 65'536U * 9U / 11U);
  CHECK_TRUE(l.hiQ16 > 65'536U * 11U / 9U);
  CHECK_TRUE(classifyInterval(1100U, 900U, l, nullptr).fault == PulseFault::None);
  CHECK_TRUE(classifyInterval(900U, 1100U, l, nullptr).fault == PulseFault::None);
  const auto dead = classifyInterval(1900U, 1000U, l, nullptr);
  CHECK_TRUE(dead.fault == PulseFault::Missing);
  CHECK_EQUAL(1U, dead.missing);
  const auto twoDead = classifyInterval(3050U, 1000U, l, nullptr);
  CHECK_EQUAL(2U, twoDead.missing);
  CHECK_TRUE(classifyInterval(520U, 1000U, l, nullptr).fault == PulseFault::Spurious);
  CHECK_TRUE(classifyInterval(5U, 1000U, l, nullptr).fault == PulseFault::Spurious);
  CHECK_TRUE(classifyInterval(5U, 0U, l, nullptr).fault == PulseFault::None);  // no reference yet
}

TEST(PulseHealth, LearnedLimitsFlagAMovedPulseWithoutRenumbering) {
  const RatioLimits s = structuralLimits(65'536U * 11U / 10U, 6'554U, 16'384U);
  const RatioLimits l = learnedLimits(65'536U * 11U / 10U, 655U);  // expected 1.1, 1 % margin
  CHECK_TRUE(classifyInterval(1100U, 1000U, s, &l).fault == PulseFault::None);
  CHECK_TRUE(classifyInterval(1050U, 1000U, s, &l).fault == PulseFault::Moved);
  CHECK_TRUE(classifyInterval(2100U, 1000U, s, &l).fault == PulseFault::Missing);
}
