// FastNormalCdf (src/analysis/normal_cdf.hpp) against a long-double erfc: the stated bound
// kFastNormalCdfError holds on random points, on every interval's ends and beyond the table.
#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <limits>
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

// Beyond the table the values are std::erfc's bit for bit, also where they are returned without
// the call (1 for z >= 9, 0 where -z / sqrt 2 >= 28): on dense random sweeps of both tails, at the
// ends of both shortcuts and on either side of them, and through many()
TEST(FastNormalCdf, IsStdErfcBitForBitOnDenseSweepsOfBothTails) {
  const an::FastNormalCdf& cdf = an::FastNormalCdf::instance();
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> far(9.0, 60.0);
  std::size_t differ = 0;
  double first = 0.0;  // the first z that differs
  std::vector<double> z;
  for (int i = 0; i < 1000000; ++i) {
    const double x = far(rng);
    z.push_back(x);
    z.push_back(-x);
  }
  const double zeroFrom = -28.0 / 0.70710678118654752;  // where -z / sqrt 2 reaches 28
  const double inf = std::numeric_limits<double>::infinity();
  for (double e : {9.0, zeroFrom, 39.59797974644666, 1e3, 1e300, inf}) {
    for (double v :
         {e, std::nextafter(e, 0.0), std::nextafter(e, inf), -e, std::nextafter(-e, 0.0), std::nextafter(-e, -inf)}) {
      z.push_back(v);
    }
  }
  for (int k = -2000; k <= 2000; ++k) {  // ulps on either side of -z / sqrt 2 = 28
    z.push_back(zeroFrom + k * 1e-13);
  }
  for (double v : z) {
    if (std::fabs(v) < 9.0) {
      continue;  // inside the table (its own tests above)
    }
    const double want = an::normalCdf(v);
    double many = 0.0;
    cdf.many(&v, &many, 1);
    if (std::memcmp(&want, &many, sizeof want) != 0 || cdf(v) != want || std::signbit(cdf(v)) != std::signbit(want)) {
      if (differ++ == 0) {
        first = v;
      }
    }
  }
  EXPECT_EQ(differ, 0U) << "first at z = " << first;
  EXPECT_EQ(cdf(9.0), 1.0);
  EXPECT_EQ(cdf(-40.0), 0.0);
  EXPECT_GT(cdf(-38.0), 0.0);  // still std::erfc's (subnormal) value, inside both shortcuts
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
