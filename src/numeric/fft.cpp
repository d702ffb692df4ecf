#include "rwtacho/numeric/fft.hpp"

#include <cmath>
#include <complex>

namespace rwtacho::numeric {

namespace {
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; (j & bit) != 0; bit >>= 1) {
      j ^= bit;
    }
    j ^= bit;
    if (i < j) {
      std::swap(a[i], a[j]);
    }
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2.0 * 3.141592653589793 / static_cast<double>(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t j = 0; j < len / 2; ++j) {
        const std::complex<double> u = a[i + j];
        const std::complex<double> v = a[i + j + len / 2] * w;
        a[i + j] = u + v;
        a[i + j + len / 2] = u - v;
        w *= wl;
      }
    }
  }
}
}  // namespace

std::vector<double> powerSpectrum(const std::vector<double>& x, std::size_t& paddedLength) {
  std::size_t m = 1;
  while (m < x.size()) {
    m <<= 1;
  }
  paddedLength = m;
  double mean = 0.0;
  for (double v : x) {
    mean += v;
  }
  mean /= static_cast<double>(x.empty() ? 1 : x.size());
  std::vector<std::complex<double>> a(m, {0.0, 0.0});
  for (std::size_t i = 0; i < x.size(); ++i) {
    a[i] = x[i] - mean;
  }
  fft(a);
  std::vector<double> p(m / 2 + 1);
  const double norm = 1.0 / static_cast<double>(x.empty() ? 1 : x.size());
  for (std::size_t k = 0; k <= m / 2; ++k) {
    p[k] = std::norm(a[k]) * norm;
  }
  return p;
}

}  // namespace rwtacho::numeric
