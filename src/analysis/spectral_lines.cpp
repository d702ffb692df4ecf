#include "rwtacho/analysis/spectral_lines.hpp"

#include <algorithm>
#include <cmath>

namespace rwtacho::analysis {

std::vector<double> spectrumBackground(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<double> bg(m, 0.0);
  if (m < 3) {
    return bg;
  }
  // the median on log-spaced centres (a window per bin would cost M^2/2), interpolated in log-log
  std::vector<std::size_t> centres;
  for (double c = 1.0; c < static_cast<double>(m); c = std::max(c + 1.0, c * 1.05)) {
    centres.push_back(static_cast<std::size_t>(c));
  }
  centres.push_back(m - 1);
  std::vector<double> med(centres.size(), 0.0);
  std::vector<double> w;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const std::size_t k = centres[i];
    const std::size_t half = std::max<std::size_t>(8, k / 2);
    const std::size_t lo = k > half ? k - half : 1;
    const std::size_t hi = std::min(m - 1, k + half);
    w.assign(p.begin() + static_cast<std::ptrdiff_t>(lo), p.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
    std::nth_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(w.size() / 2), w.end());
    med[i] = std::max(w[w.size() / 2], 1e-300) / std::log(2.0);
  }
  std::size_t j = 0;
  for (std::size_t k = 1; k < m; ++k) {
    while (j + 1 < centres.size() && centres[j + 1] < k) {
      ++j;
    }
    if (j + 1 >= centres.size() || centres[j] >= k) {
      bg[k] = med[j];
      continue;
    }
    const double x0 = std::log(static_cast<double>(centres[j]));
    const double x1 = std::log(static_cast<double>(centres[j + 1]));
    const double a = (std::log(static_cast<double>(k)) - x0) / (x1 - x0);
    bg[k] = std::exp((1.0 - a) * std::log(med[j]) + a * std::log(med[j + 1]));
  }
  bg[0] = bg[1];
  return bg;
}

int revolutionHarmonic(double f, double revPerSample, double tol, int maxHarmonic, bool& aliased) {
  aliased = false;
  if (!(revPerSample > 0.0)) {
    return 0;
  }
  for (int h = 1; h <= maxHarmonic; ++h) {
    const double x = h * revPerSample;
    const double frac = x - std::floor(x);
    const double folded = std::min(frac, 1.0 - frac);
    if (std::fabs(folded - f) <= tol) {
      aliased = x > 0.5;
      return h;
    }
  }
  return 0;
}

std::vector<SpectralLine> findSpectralLines(const std::vector<double>& p, std::size_t paddedLength, std::size_t samples,
                                            double tsSec, double revPerSample, const std::vector<double>& background,
                                            std::size_t maxLines, double maxFalseAlarm, int maxHarmonic) {
  std::vector<SpectralLine> out;
  if (p.size() < 4 || paddedLength == 0 || background.size() != p.size()) {
    return out;
  }
  double meanPower = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) {
    meanPower += p[k];
  }
  meanPower /= static_cast<double>(p.size() - 1);
  // zero padding interpolates: the independent ordinates are the samples/2 Fourier frequencies
  const double independent = std::max(1.0, 0.5 * static_cast<double>(samples));
  const double threshold = std::log(independent / maxFalseAlarm);
  // a line needs at least kMinCycles cycles over the log: slower than that, a "line" is a trend
  // or a random walk's wander, and the background cannot be told from it
  constexpr double kMinCycles = 4.0;
  const auto kMin = std::max<std::size_t>(
      2, static_cast<std::size_t>(std::ceil(kMinCycles * static_cast<double>(paddedLength) /
                                            static_cast<double>(std::max<std::size_t>(samples, 1)))));
  std::vector<std::size_t> idx;
  for (std::size_t k = kMin; k + 1 < p.size(); ++k) {
    if (p[k] > p[k - 1] && p[k] >= p[k + 1] && background[k] > 0.0 && p[k] / background[k] > threshold) {
      idx.push_back(k);
    }
  }
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return p[a] / background[a] > p[b] / background[b]; });
  const double tol = 2.0 / static_cast<double>(std::max<std::size_t>(samples, 1));
  for (std::size_t i = 0; i < idx.size() && out.size() < maxLines; ++i) {
    const std::size_t k = idx[i];
    SpectralLine l;
    l.cyclesPerSample = static_cast<double>(k) / static_cast<double>(paddedLength);
    l.hz = l.cyclesPerSample / tsSec;
    l.perRevolution = revPerSample > 0.0 ? l.cyclesPerSample / revPerSample : 0.0;
    l.power = meanPower > 0.0 ? p[k] / meanPower : 0.0;
    l.aboveBackground = p[k] / background[k];
    l.falseAlarm = std::min(1.0, independent * std::exp(-l.aboveBackground));
    l.harmonic = revolutionHarmonic(l.cyclesPerSample, revPerSample, tol, maxHarmonic, l.aliased);
    out.push_back(l);
  }
  return out;
}

}  // namespace rwtacho::analysis
