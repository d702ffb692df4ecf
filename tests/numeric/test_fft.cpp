// numeric::powerSpectrum against a direct DFT, and a pure tone's line where it belongs.
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "rwtacho/numeric/fft.hpp"

namespace nu = rwtacho::numeric;

namespace {

/// |X_k|^2 / N of the zero-padded, mean-removed sequence by the definition (O(M N)).
std::vector<double> directPower(std::vector<double> x, std::size_t m) {
  double mean = 0.0;
  for (double v : x) {
    mean += v;
  }
  mean /= static_cast<double>(x.size());
  for (double& v : x) {
    v -= mean;
  }
  std::vector<double> p(m / 2 + 1);
  for (std::size_t k = 0; k <= m / 2; ++k) {
    double re = 0.0;
    double im = 0.0;
    for (std::size_t n = 0; n < x.size(); ++n) {
      const double a = -2.0 * M_PI * static_cast<double>(k * n) / static_cast<double>(m);
      re += x[n] * std::cos(a);
      im += x[n] * std::sin(a);
    }
    p[k] = (re * re + im * im) / static_cast<double>(x.size());
  }
  return p;
}

}  // namespace

TEST(PowerSpectrum, PaddsToAPowerOfTwoAndMatchesTheDefinition) {
  std::vector<double> x(37);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = std::sin(0.7 * static_cast<double>(i)) + 0.3 * static_cast<double>(i % 5);
  }
  std::size_t m = 0;
  const std::vector<double> p = nu::powerSpectrum(x, m);
  EXPECT_EQ(m, 64U);
  ASSERT_EQ(p.size(), m / 2 + 1);
  const std::vector<double> ref = directPower(x, m);
  double scale = 0.0;
  for (double v : ref) {
    scale = std::max(scale, v);
  }
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(p[k], ref[k], 1e-9 * scale) << "bin " << k;
  }
  EXPECT_NEAR(p[0], 0.0, 1e-9 * scale);  // the mean is removed
}

TEST(PowerSpectrum, APureToneHasItsLineAtItsFrequency) {
  const std::size_t n = 1024;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 2.0 + std::cos(2.0 * M_PI * 100.0 * static_cast<double>(i) / static_cast<double>(n));
  }
  std::size_t m = 0;
  const std::vector<double> p = nu::powerSpectrum(x, m);
  ASSERT_EQ(m, n);
  std::size_t best = 1;
  for (std::size_t k = 1; k < p.size(); ++k) {
    best = p[k] > p[best] ? k : best;
  }
  EXPECT_EQ(best, 100U);
  EXPECT_NEAR(p[100], n / 4.0, 1e-6 * n);  // |X|^2/N of a unit cosine: (N/2)^2 / N
}
