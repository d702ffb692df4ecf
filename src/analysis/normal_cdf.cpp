// The table of FastNormalCdf (normal_cdf.hpp): Chebyshev interpolation of a long-double erfc on
// each interval, written as a polynomial in the interval's own variable t in [-1, 1].
#include "normal_cdf.hpp"

#include <array>

namespace rwtacho::analysis {

FastNormalCdf::FastNormalCdf() : coef_{} {
  constexpr int kN = kDegree + 1;
  const long double pi = 3.141592653589793238462643383279502884L;
  const long double invSqrt2 = 0.707106781186547524400844362104849039L;
  for (int i = 0; i < kIntervals; ++i) {
    const long double half = 0.5L * kWidth;
    const long double mid = static_cast<long double>(i) * kWidth + half;
    std::array<long double, kN> f{};
    for (int k = 0; k < kN; ++k) {
      const long double t = std::cos(pi * (k + 0.5L) / kN);
      f[static_cast<std::size_t>(k)] = 0.5L * std::erfc((mid + half * t) * invSqrt2);  // Phi(-x)
    }
    // Chebyshev coefficients, then the sum of c_j T_j(t) expanded in powers of t
    std::array<long double, kN> mono{};
    std::array<long double, kN> tPrev{};  // T_(j-2)
    std::array<long double, kN> tCur{};   // T_(j-1)
    for (int j = 0; j < kN; ++j) {
      long double s = 0.0L;
      for (int k = 0; k < kN; ++k) {
        s += f[static_cast<std::size_t>(k)] * std::cos(pi * j * (k + 0.5L) / kN);
      }
      const long double cj = (j == 0 ? 1.0L : 2.0L) * s / kN;
      std::array<long double, kN> tj{};
      if (j == 0) {
        tj[0] = 1.0L;
      } else if (j == 1) {
        tj[1] = 1.0L;
      } else {
        for (int k = 0; k + 1 < kN; ++k) {
          tj[static_cast<std::size_t>(k + 1)] += 2.0L * tCur[static_cast<std::size_t>(k)];
        }
        for (int k = 0; k < kN; ++k) {
          tj[static_cast<std::size_t>(k)] -= tPrev[static_cast<std::size_t>(k)];
        }
      }
      for (int k = 0; k < kN; ++k) {
        mono[static_cast<std::size_t>(k)] += cj * tj[static_cast<std::size_t>(k)];
      }
      tPrev = tCur;
      tCur = tj;
    }
    for (int k = 0; k < kN; ++k) {
      coef_[i * kN + k] = static_cast<double>(mono[static_cast<std::size_t>(k)]);
    }
  }
}

const FastNormalCdf& FastNormalCdf::instance() {
  static const FastNormalCdf table;
  return table;
}

}  // namespace rwtacho::analysis
