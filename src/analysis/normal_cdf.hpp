// The standard normal distribution function: std::erfc, and a table of polynomials that gives the
// same values to within kFastNormalCdfError at a fraction of the cost (the edge jitter's emission
// evaluates it once per pulse near each boundary, per forward pass).
#pragma once

#include <cmath>

namespace rwtacho::analysis {

inline double normalCdf(double z) { return 0.5 * std::erfc(-z * 0.70710678118654752); }

/// The largest |fastNormalCdf(z) - Phi(z)| over every z, tested against a long-double erfc on
/// random and on the table's interval ends (tests/analysis/engine/test_normal_cdf.cpp).
constexpr double kFastNormalCdfError = 2.5e-16;

/// Phi(-x) for 0 <= x < 9 as polynomials of degree 9 on intervals of width 1/16 (interpolated at
/// Chebyshev nodes of a long-double erfc when first used); beyond that, and for NaN, std::erfc.
class FastNormalCdf {
 public:
  static constexpr int kDegree = 9;
  static constexpr double kWidth = 1.0 / 16.0;
  static constexpr double kRange = 9.0;
  static constexpr int kIntervals = 144;  // kRange / kWidth

  double operator()(double z) const {
    const double x = std::fabs(z);
    if (!(x < kRange)) {
      return normalCdf(z);
    }
    const int i = static_cast<int>(x * (1.0 / kWidth));
    const double t = (x - i * kWidth) * (2.0 / kWidth) - 1.0;  // in [-1, 1] on the interval
    const double* c = coef_ + i * (kDegree + 1);
    double r = c[kDegree];
    for (int k = kDegree - 1; k >= 0; --k) {
      r = r * t + c[k];
    }
    return z < 0.0 ? r : 1.0 - r;
  }

  /// The table, built on first use (thread-safe).
  static const FastNormalCdf& instance();

 private:
  FastNormalCdf();
  double coef_[kIntervals * (kDegree + 1)];
};

}  // namespace rwtacho::analysis
