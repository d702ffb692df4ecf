// A number in the report's words (report_number.hpp), shared by the terminal report and the plots.
#include <cmath>
#include <gtest/gtest.h>

#include "report_number.hpp"

namespace an = rwtacho::analysis;

TEST(ReportNumber, SignificantDigitsAndNan) {
  EXPECT_EQ(an::reportNumber(0.123456), "0.1235");  // 4 significant digits by default
  EXPECT_EQ(an::reportNumber(1234567.0), "1.235e+06");
  EXPECT_EQ(an::reportNumber(2.5, 2), "2.5");
  EXPECT_EQ(an::reportNumber(0.00012345, 3), "0.000123");
  EXPECT_EQ(an::reportNumber(NAN), "nan");
  EXPECT_EQ(an::reportNumber(INFINITY), "nan");  // not finite: no figure
}
