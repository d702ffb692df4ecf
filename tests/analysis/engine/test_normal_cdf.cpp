// FastNormalCdf (src/analysis/normal_cdf.hpp) against a long-double erfc: the stated bound
// kFastNormalCdfError holds on random points, on every interval's ends and beyond the table.
#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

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

// many() (four at a time, the emission's row) gives operator()'s values bit for bit, in place too,
// on random points, beyond the table, on NaN and for every length's tail (on main: no many(), the
// test does not compile)
TEST(FastNormalCdf, ManyIsOneByOneBitForBit) {
  const an::FastNormalCdf& cdf = an::FastNormalCdf::instance();
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> z(-11.0, 11.0);
  std::size_t compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int n = static_cast<int>(rng() % 40);
    std::vector<double> in(static_cast<std::size_t>(n));
    for (auto& x : in) {
      x = z(rng);
    }
    if (n > 0 && trial % 7 == 0) {
      in[rng() % static_cast<std::size_t>(n)] = std::nan("");
    }
    if (n > 0 && trial % 11 == 0) {
      in[rng() % static_cast<std::size_t>(n)] = trial % 2 == 0 ? 9.0 : -8.999999999999998;
    }
    std::vector<double> out(in.size(), -1.0);
    cdf.many(in.data(), out.data(), n);
    std::vector<double> inPlace = in;
    cdf.many(inPlace.data(), inPlace.data(), n);
    for (std::size_t i = 0; i < in.size(); ++i) {
      const double want = cdf(in[i]);
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(out[i]) && std::isnan(inPlace[i]));
        continue;
      }
      ASSERT_EQ(out[i], want) << in[i];
      ASSERT_EQ(inPlace[i], want) << in[i];
      ++compared;
    }
  }
  EXPECT_GT(compared, 300000U);
}
