// poissonBinomialBand (src/analysis/poisson_binomial.hpp): the band equals the full DP bit for bit,
// and the full DP equals enumeration of every outcome.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

#include "poisson_binomial.hpp"

namespace an = rwtacho::analysis;

namespace {

/// The whole distribution by the DP over all n + 1 entries (the emission's computation before the band).
std::vector<double> fullDp(const std::vector<double>& q) {
  std::vector<double> dp(q.size() + 1, 0.0);
  dp[0] = 1.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    for (std::size_t k = i + 1; k-- > 0;) {
      dp[k + 1] += dp[k] * q[i];
      dp[k] *= (1.0 - q[i]);
    }
  }
  return dp;
}

std::vector<double> randomQ(std::mt19937_64& rng, int n) {
  // sorted from near 1 to near 0, as the pulses from below the boundary to above it, with some
  // exact 0 and 1 and some tiny tails
  std::uniform_real_distribution<double> u(-12.0, 12.0);
  std::vector<double> q(static_cast<std::size_t>(n));
  for (auto& x : q) {
    const double z = u(rng);
    x = z > 11.5 ? 1.0 : z < -11.5 ? 0.0 : 0.5 * std::erfc(-z / std::sqrt(2.0));
  }
  std::sort(q.begin(), q.end(), [](double a, double b) { return a > b; });
  return q;
}

}  // namespace

TEST(PoissonBinomialBand, EqualsTheFullDpBitForBitOnRandomBands) {
  std::mt19937_64 rng(7);
  std::vector<double> scratch;
  int compared = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 40);
    const std::vector<double> q = randomQ(rng, n);
    const std::vector<double> full = fullDp(q);
    const int kLo = static_cast<int>(rng() % static_cast<unsigned>(n + 8)) - 4;
    const int kHi = kLo + static_cast<int>(rng() % 12);
    std::vector<double> band(static_cast<std::size_t>(kHi - kLo + 1), -1.0);
    an::poissonBinomialBand(q.data(), n, kLo, kHi, band.data(), scratch);
    for (int k = kLo; k <= kHi; ++k) {
      const double want = (k >= 0 && k <= n) ? full[static_cast<std::size_t>(k)] : 0.0;
      ASSERT_EQ(band[static_cast<std::size_t>(k - kLo)], want) << "n " << n << " k " << k << " trial " << trial;
      ++compared;
    }
  }
  EXPECT_GT(compared, 10000);
}

TEST(PoissonBinomialBand, EqualsEnumerationOfEveryOutcome) {
  std::mt19937_64 rng(11);
  std::vector<double> scratch;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 14);
    const std::vector<double> q = randomQ(rng, n);
    std::vector<double> byK(static_cast<std::size_t>(n) + 1, 0.0);
    for (int mask = 0; mask < (1 << n); ++mask) {
      double p = 1.0;
      int k = 0;
      for (int i = 0; i < n; ++i) {
        const bool in = ((mask >> i) & 1) != 0;
        p *= in ? q[static_cast<std::size_t>(i)] : 1.0 - q[static_cast<std::size_t>(i)];
        k += in ? 1 : 0;
      }
      byK[static_cast<std::size_t>(k)] += p;
    }
    std::vector<double> band(static_cast<std::size_t>(n) + 1);
    an::poissonBinomialBand(q.data(), n, 0, n, band.data(), scratch);
    for (int k = 0; k <= n; ++k) {
      EXPECT_NEAR(band[static_cast<std::size_t>(k)], byK[static_cast<std::size_t>(k)], 1e-14)
          << "n " << n << " k " << k;
    }
  }
}

TEST(PoissonBinomialBand, IsZeroOutsideZeroToN) {
  const std::vector<double> q{0.3, 0.6};
  std::vector<double> scratch;
  std::vector<double> band(3, -1.0);
  an::poissonBinomialBand(q.data(), 2, 3, 5, band.data(), scratch);
  EXPECT_EQ(band, std::vector<double>(3, 0.0));
  an::poissonBinomialBand(q.data(), 2, -3, -1, band.data(), scratch);
  EXPECT_EQ(band, std::vector<double>(3, 0.0));
}
