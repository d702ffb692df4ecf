// FastNormalCdf (src/analysis/normal_cdf.hpp) against a long-double erfc: the stated bound
// kFastNormalCdfError holds on random points, on every interval's ends and beyond the table.
#include <cmath>
#include <gtest/gtest.h>
#include <random>

#include "normal_cdf.hpp"

namespace an = rwtacho::analysis;

namespace {

long double phiRef(double z) { return 0.5L * std::erfc(-static_cast<long double>(z) / std::sqrt(2.0L)); }

double errorAt(double z) {
  return static_cast<double>(std::fabs(static_cast<long double>(an::FastNormalCdf::instance()(z)) - phiRef(z)));
}

}  // namespace

TEST(FastNormalCdf, StaysWithinItsStatedErrorOnRandomPoints) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> z(-10.0, 10.0);
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    worst = std::max(worst, errorAt(z(rng)));
  }
  EXPECT_LE(worst, an::kFastNormalCdfError);
  // and it is not std::erfc itself: the bound is about the table's polynomials
  EXPECT_GT(worst, 0.0);
}

TEST(FastNormalCdf, StaysWithinItsStatedErrorAtEveryIntervalEnd) {
  using T = an::FastNormalCdf;
  double worst = 0.0;
  for (int i = 0; i <= T::kIntervals; ++i) {
    const double x = i * T::kWidth;
    for (double z : {x, -x, std::nextafter(x, 0.0), -std::nextafter(x, 0.0), std::nextafter(x, 100.0),
                     -std::nextafter(x, 100.0)}) {
      worst = std::max(worst, errorAt(z));
    }
  }
  EXPECT_LE(worst, an::kFastNormalCdfError);
}

TEST(FastNormalCdf, IsStdErfcBeyondTheTableAndOnNaN) {
  for (double z : {9.0, -9.0, 12.5, -12.5, -38.0, 40.0}) {
    EXPECT_EQ(an::FastNormalCdf::instance()(z), an::normalCdf(z)) << z;
  }
  EXPECT_TRUE(std::isnan(an::FastNormalCdf::instance()(std::nan(""))));
  EXPECT_EQ(an::FastNormalCdf::instance()(0.0), 0.5);
}
