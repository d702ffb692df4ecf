// The standard normal distribution function: std::erfc, and a table of polynomials that gives the
// same values to within kFastNormalCdfError at a fraction of the cost (the edge jitter's emission
// evaluates it once per pulse near each boundary, per forward pass).
#pragma once

#include <cmath>

namespace rwtacho::analysis {

inline double normalCdf(double z) { return 0.5 * std::erfc(-z * 0.70710678118654752); }

/// normalCdf(z) bit for bit, without std::erfc's call where its value is exactly 1 (z >= 9:
/// erfc(a) = 2 - tiny for a <= -6 rounds to 2) or exactly 0 (-z / sqrt 2 >= 28: erfc underflows);
/// tested on dense sweeps of both tails (test FastNormalCdf.IsStdErfcBitForBitOnDenseSweepsOfBothTails)
inline double normalCdfTails(double z) {
  if (z >= 9.0) {
    return 1.0;
  }
  if (-z * 0.70710678118654752 >= 28.0) {
    return 0.0;
  }
  return normalCdf(z);
}

/// An upper bound on Phi(-9) (1.1285884e-19): below any emission floor the engine uses.
constexpr double kPhiAtMinus9Bound = 1.13e-19;

/// The largest |fastNormalCdf(z) - Phi(z)| over every z, tested against a long-double erfc on
/// random and on the table's interval ends (tests/analysis/engine/test_normal_cdf.cpp).
constexpr double kFastNormalCdfError = 2.5e-16;

/// Phi(-x) for 0 <= x < 9 as polynomials of degree 9 on intervals of width 1/16 (interpolated at
/// Chebyshev nodes of a long-double erfc when first used); beyond that, and for NaN, std::erfc's
/// values (1 and 0 without the call where std::erfc gives exactly those).
class FastNormalCdf {
 public:
  static constexpr int kDegree = 9;
  static constexpr double kWidth = 1.0 / 16.0;
  static constexpr double kRange = 9.0;
  static constexpr int kIntervals = 144;  // kRange / kWidth

  double operator()(double z) const {
    const double x = std::fabs(z);
    if (!(x < kRange)) {
      // std::erfc's own values, without its call where they are exactly 1 or 0 (issue 13: a jitter
      // of 0.1 spacings asks for Phi far out for most pulses of its rows, a fifth of the edge
      // jitter's block fit was in std::erfc)
      return normalCdfTails(z);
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

  /// out[i] = (*this)(z[i]) for i < n, bit for bit (out may be z): four at a time, each with the
  /// same operations in the same order as operator(), the four Horner chains side by side so the
  /// CPU overlaps their latencies.
  void many(const double* z, double* out, int n) const {
    int i = 0;
    for (; i + 4 <= n; i += 4) {
      const double z0 = z[i], z1 = z[i + 1], z2 = z[i + 2], z3 = z[i + 3];
      const double x0 = std::fabs(z0), x1 = std::fabs(z1), x2 = std::fabs(z2), x3 = std::fabs(z3);
      if (!(x0 < kRange && x1 < kRange && x2 < kRange && x3 < kRange)) {
        for (int j = 0; j < 4; ++j) {
          out[i + j] = (*this)(z[i + j]);
        }
        continue;
      }
      const int i0 = static_cast<int>(x0 * (1.0 / kWidth)), i1 = static_cast<int>(x1 * (1.0 / kWidth));
      const int i2 = static_cast<int>(x2 * (1.0 / kWidth)), i3 = static_cast<int>(x3 * (1.0 / kWidth));
      const double t0 = (x0 - i0 * kWidth) * (2.0 / kWidth) - 1.0, t1 = (x1 - i1 * kWidth) * (2.0 / kWidth) - 1.0;
      const double t2 = (x2 - i2 * kWidth) * (2.0 / kWidth) - 1.0, t3 = (x3 - i3 * kWidth) * (2.0 / kWidth) - 1.0;
      const double* c0 = coef_ + i0 * (kDegree + 1);
      const double* c1 = coef_ + i1 * (kDegree + 1);
      const double* c2 = coef_ + i2 * (kDegree + 1);
      const double* c3 = coef_ + i3 * (kDegree + 1);
      double r0 = c0[kDegree], r1 = c1[kDegree], r2 = c2[kDegree], r3 = c3[kDegree];
#pragma GCC unroll 9
      for (int k = kDegree - 1; k >= 0; --k) {
        r0 = r0 * t0 + c0[k];
        r1 = r1 * t1 + c1[k];
        r2 = r2 * t2 + c2[k];
        r3 = r3 * t3 + c3[k];
      }
      out[i] = z0 < 0.0 ? r0 : 1.0 - r0;
      out[i + 1] = z1 < 0.0 ? r1 : 1.0 - r1;
      out[i + 2] = z2 < 0.0 ? r2 : 1.0 - r2;
      out[i + 3] = z3 < 0.0 ? r3 : 1.0 - r3;
    }
    for (; i < n; ++i) {
      out[i] = (*this)(z[i]);
    }
  }

  /// The table, built on first use (thread-safe).
  static const FastNormalCdf& instance();

 private:
  FastNormalCdf();
  double coef_[kIntervals * (kDegree + 1)];
};

}  // namespace rwtacho::analysis
