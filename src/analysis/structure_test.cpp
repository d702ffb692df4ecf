#include "rwtacho/analysis/structure_test.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace rwtacho::analysis {

namespace {

/// Regularized lower incomplete gamma P(a, x) by its series (x < a + 1).
double gammaSeries(double a, double x) {
  double sum = 1.0 / a;
  double term = sum;
  for (int k = 1; k < 1000; ++k) {
    term *= x / (a + k);
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * 1e-15) {
      break;
    }
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

/// Regularized upper incomplete gamma Q(a, x) by its continued fraction (x >= a + 1), Lentz's method.
double gammaContinuedFraction(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / tiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    d = std::fabs(d) < tiny ? tiny : d;
    c = b + an / c;
    c = std::fabs(c) < tiny ? tiny : c;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-15) {
      break;
    }
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

/// P(X >= k) for X Poisson with mean lambda: the regularized lower incomplete gamma P(k, lambda).
double poissonAtLeast(double k, double lambda) {
  if (!(k > 0.0)) {
    return 1.0;
  }
  if (!(lambda > 0.0)) {
    return 0.0;
  }
  return lambda < k + 1.0 ? std::min(1.0, gammaSeries(k, lambda))
                          : std::max(0.0, 1.0 - gammaContinuedFraction(k, lambda));
}

/// P(X <= k) for X Poisson with mean lambda: Q(k + 1, lambda).
double poissonAtMost(double k, double lambda) {
  if (k < 0.0) {
    return 0.0;
  }
  return 1.0 - poissonAtLeast(k + 1.0, lambda);
}

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

/// The sums of the first n observed and expected values (events and their expectation).
std::pair<double, double> totals(const std::vector<double>& observed, const std::vector<double>& expected,
                                 std::size_t n) {
  double so = 0.0;
  double se = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    so += observed[i];
    se += expected[i];
  }
  return {so, se};
}

}  // namespace

double chiSquareSurvival(double chi2, int dof) {
  if (dof <= 0 || !(chi2 > 0.0)) {
    return 1.0;
  }
  const double a = 0.5 * dof;
  const double x = 0.5 * chi2;
  return x < a + 1.0 ? std::max(0.0, 1.0 - gammaSeries(a, x)) : gammaContinuedFraction(a, x);
}

double chiSquareCdf(double chi2, int dof) {
  if (dof <= 0 || !(chi2 > 0.0)) {
    return 0.0;
  }
  const double a = 0.5 * dof;
  const double x = 0.5 * chi2;
  return x < a + 1.0 ? std::min(1.0, gammaSeries(a, x)) : std::max(0.0, 1.0 - gammaContinuedFraction(a, x));
}

StructureTest tooRegularTest(const std::string& breakdown, const std::vector<double>& observed,
                             const std::vector<double>& expected) {
  StructureTest t;
  t.breakdown = breakdown;
  const std::size_t n = std::min(observed.size(), expected.size());
  const auto [so, se] = totals(observed, expected, n);
  if (!(so > 0.0) || !(se > 0.0)) {
    return t;
  }
  const int blocks = std::clamp(static_cast<int>(std::floor(so / kRegularityEventsPerBlock)), 2, kRegularityMaxBlocks);
  std::vector<double> o(static_cast<std::size_t>(blocks), 0.0);
  std::vector<double> e(o.size(), 0.0);
  std::vector<double> v(o.size(), 0.0);
  const double scale = so / se;
  for (std::size_t i = 0; i < n; ++i) {
    const auto b =
        std::min<std::size_t>(static_cast<std::size_t>(blocks) - 1, i * static_cast<std::size_t>(blocks) / n);
    const double m = expected[i] * scale;
    const double f = m - std::floor(m);
    o[b] += observed[i];
    e[b] += m;
    v[b] += f * (1.0 - f);
  }
  int populated = 0;
  double chi2 = 0.0;
  for (std::size_t b = 0; b < o.size(); ++b) {
    if (!(v[b] > 0.0)) {
      continue;  // a block whose counts could be certain says nothing about randomness
    }
    ++populated;
    chi2 += (o[b] - e[b]) * (o[b] - e[b]) / v[b];
  }
  if (populated < 2) {
    return t;
  }
  t.tested = true;
  t.chi2 = chi2;
  t.dof = populated - 1;
  t.mean = so / static_cast<double>(populated);
  t.pValue = chiSquareCdf(chi2, t.dof);
  t.structured = t.pValue < kStructurePValue;
  return t;
}

StructureTest meanByBinTest(const std::string& breakdown, const std::vector<double>& x, const std::vector<int>& bin,
                            int nBins) {
  StructureTest t;
  t.breakdown = breakdown;
  std::vector<double> sum(static_cast<std::size_t>(std::max(nBins, 0)), 0.0);
  std::vector<std::size_t> cnt(sum.size(), 0);
  double s = 0.0;
  double s2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size() && i < bin.size(); ++i) {
    if (bin[i] < 0 || bin[i] >= nBins) {
      continue;
    }
    sum[static_cast<std::size_t>(bin[i])] += x[i];
    ++cnt[static_cast<std::size_t>(bin[i])];
    s += x[i];
    s2 += x[i] * x[i];
    ++n;
  }
  if (n == 0) {
    return t;
  }
  const double dn = static_cast<double>(n);
  t.mean = s / dn;
  const double var = std::max(0.0, s2 / dn - t.mean * t.mean);
  int populated = 0;
  double chi2 = 0.0;
  t.worstMean = -INFINITY;
  for (std::size_t b = 0; b < sum.size(); ++b) {
    if (cnt[b] == 0) {
      continue;
    }
    ++populated;
    const double m = sum[b] / static_cast<double>(cnt[b]);
    if (var > 0.0) {
      chi2 += static_cast<double>(cnt[b]) * (m - t.mean) * (m - t.mean) / var;
    }
    t.structuredNats += static_cast<double>(cnt[b]) * std::max(0.0, m - t.mean) / dn;
    if (m > t.worstMean) {
      t.worstMean = m;
      t.worstBin = b;
    }
  }
  if (populated < 2 || !(var > 0.0)) {
    t.worstMean = std::isfinite(t.worstMean) ? t.worstMean : 0.0;
    return t;
  }
  t.tested = true;
  t.chi2 = chi2;
  t.dof = populated - 1;
  t.pValue = chiSquareSurvival(chi2, t.dof);
  t.structured = t.pValue < kStructurePValue;
  return t;
}

StructureTest countsByBinTest(const std::string& breakdown, const std::vector<double>& observed,
                              const std::vector<double>& expected, const std::vector<int>& bin, int nBins) {
  StructureTest t;
  t.breakdown = breakdown;
  std::vector<double> o(static_cast<std::size_t>(std::max(nBins, 0)), 0.0);
  std::vector<double> e(o.size(), 0.0);
  double so = 0.0;
  double se = 0.0;
  for (std::size_t i = 0; i < observed.size() && i < expected.size() && i < bin.size(); ++i) {
    if (bin[i] < 0 || bin[i] >= nBins) {
      continue;
    }
    o[static_cast<std::size_t>(bin[i])] += observed[i];
    e[static_cast<std::size_t>(bin[i])] += expected[i];
    so += observed[i];
    se += expected[i];
  }
  if (!(se > 0.0) || !(so > 0.0)) {
    return t;
  }
  int populated = 0;
  double chi2 = 0.0;
  t.mean = 1.0;
  t.worstMean = -INFINITY;
  for (std::size_t b = 0; b < o.size(); ++b) {
    if (!(e[b] > 0.0)) {
      continue;
    }
    ++populated;
    const double eb = e[b] * so / se;
    chi2 += (o[b] - eb) * (o[b] - eb) / eb;
    const double ratio = o[b] / eb;                     // observed / expected: 1 without structure
    t.structuredNats += std::max(0.0, o[b] - eb) / so;  // here: the fraction of events in excess
    if (ratio > t.worstMean) {
      t.worstMean = ratio;
      t.worstBin = b;
    }
  }
  if (populated < 2) {
    t.worstMean = 0.0;
    return t;
  }
  t.tested = true;
  t.chi2 = chi2;
  t.dof = populated - 1;
  t.pValue = chiSquareSurvival(chi2, t.dof);
  // below kLeastExpectedPerBin events per bin the statistic's tail is heavier than the
  // chi-square's (a cell of mean 1 has (O - E)^2 / E of variance 3, not 2): reported, not decisive
  t.structured = t.pValue < kStructurePValue && so / populated >= kLeastExpectedPerBin;
  return t;
}

PulseTieTest pulseTieTest(const std::vector<double>& observed, const std::vector<double>& expected,
                          const std::vector<std::int64_t>& truePulses, std::int64_t pathStart, int pulsesPerRev) {
  PulseTieTest r;
  const std::size_t n = std::min(observed.size(), truePulses.size());
  if (!expected.empty() && expected.size() < n) {
    return r;
  }
  const int p = pulsesPerRev;
  if (n < 2 || p < 2) {
    return r;
  }
  // y: what is left to explain per sample; w: its variance under "no structure". With an
  // expectation, events against it (Poisson: variance = expectation); without, a residual
  // against its own mean and variance.
  std::vector<double> y(n);
  std::vector<double> w(n);
  const bool residual = expected.empty();
  if (residual) {
    double s = 0.0;
    double s2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      s += observed[i];
      s2 += observed[i] * observed[i];
    }
    const double mean = s / static_cast<double>(n);
    const double var = s2 / static_cast<double>(n) - mean * mean;
    if (!(var > 0.0)) {
      return r;
    }
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = observed[i] - mean;
      w[i] = var;
    }
  } else {
    const auto [so, se] = totals(observed, expected, n);
    if (!(so > 0.0) || !(se > 0.0)) {
      return r;
    }
    const double scale = so / se;
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = observed[i] - scale * expected[i];
      w[i] = scale * expected[i];
    }
  }
  // passes of pulse k in each sample: pulses A_(n-1)+1 .. A_n, pulse k = j mod P (computed on
  // the fly: a table would take samples x P values)
  auto forEachPasses = [&](int k, auto&& f) {
    std::int64_t a = pathStart;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t b = a + truePulses[i];
      f(i, static_cast<double>(floorDiv(b - k, p) - floorDiv(a - k, p)));
      a = b;
    }
  };
  double best = 0.0;
  double bestMean = 0.0;
  for (int k = 0; k < p; ++k) {
    double mbar = 0.0;
    forEachPasses(k, [&](std::size_t, double m) { mbar += m; });
    mbar /= static_cast<double>(n);
    double num = 0.0;
    double den = 0.0;
    forEachPasses(k, [&](std::size_t i, double m) {
      const double dm = m - mbar;
      num += y[i] * dm;
      den += w[i] * dm * dm;
    });
    if (!(den > 0.0)) {
      continue;
    }
    const double z = num / std::sqrt(den);
    if (!r.tested || std::fabs(z) > std::fabs(best)) {
      best = z;
      bestMean = mbar;
      r.pulse = k;
      r.tested = true;
    }
  }
  if (!r.tested) {
    return r;
  }
  r.z = best;
  r.pValue = std::min(1.0, std::erfc(std::fabs(best) / std::sqrt(2.0)) * p);
  r.tied = r.pValue < kStructurePValue;
  r.passesHigh = static_cast<int>(std::floor(bestMean)) + 1;
  double hiO = 0.0;
  double hiN = 0.0;
  double loO = 0.0;
  double loN = 0.0;
  forEachPasses(r.pulse, [&](std::size_t i, double m) {
    if (m >= r.passesHigh) {
      hiO += observed[i];
      hiN += 1.0;
    } else {
      loO += observed[i];
      loN += 1.0;
    }
  });
  if (!residual) {
    // events: the normal score's tail is far too thin for a few events (5 of 25 slips on one of
    // 36 pulses gives z = 7 where the exact chance is 1 in 40), so a tie is decisive only when the
    // exact Poisson tail of the events where the pulse passes agrees (times P, as the z test)
    double so = 0.0;
    double se = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      so += observed[i];
      se += expected[i];
    }
    double hiE = 0.0;
    forEachPasses(r.pulse, [&](std::size_t i, double m) {
      if (m >= r.passesHigh) {
        hiE += expected[i] * so / se;
      }
    });
    const double tail = best > 0.0 ? poissonAtLeast(hiO, hiE) : poissonAtMost(hiO, hiE);
    r.exactP = std::min(1.0, tail * p);
    r.tied = r.tied && r.exactP < kStructurePValue;
  }
  r.meanHigh = hiN > 0.0 ? hiO / hiN : 0.0;
  r.meanLow = loN > 0.0 ? loO / loN : 0.0;
  r.rateRatio = (hiN > 0.0 && loN > 0.0 && loO > 0.0) ? (hiO / hiN) / (loO / loN) : 0.0;
  return r;
}

}  // namespace rwtacho::analysis
