// Strict number parsing (include/rwtacho/io/numbers.hpp): the whole field is one finite number.
#include <gtest/gtest.h>
#include <string>

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::io {
namespace {

TEST(NumbersParseReal, AcceptsWholeFiniteNumbersOnly) {
  double v = 0.0;
  EXPECT_TRUE(parseReal(" 1.5 ", v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(parseReal("-2e-3", v));
  EXPECT_EQ(v, -2e-3);
  for (const char* bad : {"", " ", "1.5x", "x", "nan", "inf", "-inf", "1e400", "1,5", "--1"}) {
    EXPECT_FALSE(parseReal(bad, v)) << bad;
  }
}

TEST(NumbersParseInteger, RejectsFractionsAndOverflow) {
  std::int64_t v = 0;
  EXPECT_TRUE(parseInteger("18", v));
  EXPECT_EQ(v, 18);
  EXPECT_TRUE(parseInteger("-3", v));
  EXPECT_EQ(v, -3);
  for (const char* bad : {"", "1.0", "1e3", "0x10", "99999999999999999999", "12a"}) {
    EXPECT_FALSE(parseInteger(bad, v)) << bad;
  }
}

// Reproducer (issue 12): strtod stops at a NUL, so "1\0junk" from a binary file read as 1.
TEST(NumbersParse, AnEmbeddedNulIsNotTheEndOfTheNumber) {
  double v = 0.0;
  std::int64_t n = 0;
  EXPECT_FALSE(parseReal(std::string("1\0junk", 7), v));
  EXPECT_FALSE(parseReal(std::string("2\0", 2), v));
  const std::string eighteenNulThree{'1', '8', '\0', '3'};
  EXPECT_FALSE(parseInteger(eighteenNulThree, n));
}

TEST(NumbersParseRealList, NoEmptyElements) {
  std::vector<double> v;
  EXPECT_TRUE(parseRealList("1;-0.5;2", ';', v));
  EXPECT_EQ(v, (std::vector<double>{1, -0.5, 2}));
  for (const char* bad : {"", "1;;2", "1;2;", ";1", "1;x"}) {
    EXPECT_FALSE(parseRealList(bad, ';', v)) << bad;
  }
}

TEST(NumbersFormatReal, RoundTripsMeasuredValues) {
  EXPECT_EQ(formatReal(0.1), "0.1");
  EXPECT_EQ(formatReal(20.0), "20");
  EXPECT_EQ(formatReal(1e-7), "1e-07");
}

}  // namespace
}  // namespace rwtacho::io
