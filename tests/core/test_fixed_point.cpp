// Worked examples of the fixed-point formats (include/rwtacho/model/fixed_point.hpp).
#include <CppUTest/TestHarness.h>

#include "rwtacho/model/fixed_point.hpp"

using rwtacho::fx::CountQ16;
using rwtacho::fx::RpmQ16;

TEST_GROUP(FixedPoint){};

TEST(FixedPoint, RpmQ16WorkedExamples) {
  LONGS_EQUAL(3276800, RpmQ16::fromInt(50).raw);
  LONGS_EQUAL(-32768, (RpmQ16{-32768}).raw);
  LONGS_EQUAL(-1, (RpmQ16{-32768}).floorInt());  // -0.5 floors to -1
}

TEST(FixedPoint, CountQ16WorkedExamples) {
  const CountQ16 x{98304U};  // 1.5 counts
  LONGS_EQUAL(1, x.floorInt());
  LONGS_EQUAL(2, x.ceilInt());
  LONGS_EQUAL(32768, x.frac());
  LONGS_EQUAL(3, CountQ16::fromInt(3).ceilInt());
}

TEST(FixedPoint, WrappingDeltaAcrossWrap) {
  LONGS_EQUAL(5U, rwtacho::fx::wrappingDelta(0x03U, 0xFEU, 8U));
  LONGS_EQUAL(5U, rwtacho::fx::wrappingDelta(0x0003U, 0xFFFEU, 16U));
  LONGS_EQUAL(5U, rwtacho::fx::wrappingDelta(3U, 0xFFFFFFFEU, 32U));
}
