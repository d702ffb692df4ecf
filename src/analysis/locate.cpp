// LOCATE: where a model fails. Each breakdown (time, speed, wheel phase, phi_rem) is binned and
// tested against "no structure"; the summary states every breakdown that fails the test, with its
// figure; the residual spectra's lines are judged against their own background.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/numeric/fft.hpp"

namespace rwtacho::analysis {

namespace {

constexpr double kOutsideNll = 6.907755278982137;  // log(1000): probability below 1e-3
constexpr std::size_t kWorstSamples = 10;
constexpr double kLineFalseAlarm = 0.01;  // per spectrum
constexpr std::size_t kMaxLines = 5;
constexpr int kTimeBins = 20;                   // bins of the log's time span
constexpr int kSpeedBins = 10;                  // bins of the speed range
constexpr double kSpeedRangePadRpm = 1e-9;      // the top speed inside the last bin
constexpr int kPhiRemBins = 10;                 // bins of phi_rem over one pulse spacing
constexpr double kConcentratedShare = 0.5;      // the worst samples carry at least this share of the error
constexpr double kConcentratedTotalNats = 1.0;  // ... of a total error above this (nats, whole log)
constexpr double kPredictsEveryNll = 1e-3;      // mean error below this, none outside: every count predicted
constexpr double kEdgeGrowthFactor = 3.0;       // the time bins at both ends this many times the middle's ...
constexpr double kEdgeGrowthNats = 1e-3;        // ... plus this: errors grow toward both ends of the log
constexpr double kPhiRemEdgeShare = 0.9;        // an end bin of phi_rem this close to the worst: "near 0 or 360/P"

std::vector<int> binIndex(const std::vector<double>& key, double lo, double hi, int nBins) {
  std::vector<int> idx(key.size(), 0);
  const double w = (hi - lo) / nBins;
  for (std::size_t n = 0; n < key.size(); ++n) {
    idx[n] = w > 0.0 ? std::clamp(static_cast<int>(std::floor((key[n] - lo) / w)), 0, nBins - 1) : 0;
  }
  return idx;
}

std::vector<Bin> binBy(const std::vector<int>& idx, const std::vector<double>& nll, double lo, double hi, int nBins) {
  std::vector<Bin> bins(static_cast<std::size_t>(nBins));
  const double w = (hi - lo) / nBins;
  for (int i = 0; i < nBins; ++i) {
    bins[static_cast<std::size_t>(i)].lo = lo + w * i;
    bins[static_cast<std::size_t>(i)].hi = lo + w * (i + 1);
  }
  for (std::size_t n = 0; n < idx.size(); ++n) {
    Bin& b = bins[static_cast<std::size_t>(idx[n])];
    b.meanError += nll[n];
    b.outside += nll[n] > kOutsideNll ? 1.0 : 0.0;
    ++b.samples;
  }
  for (Bin& b : bins) {
    if (b.samples > 0) {
      b.meanError /= static_cast<double>(b.samples);
      b.outside /= static_cast<double>(b.samples);
    }
  }
  return bins;
}

std::string num(double v, int prec = 3) {
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

std::string pText(double p) { return p < 1e-16 ? std::string("< 1e-16") : "= " + num(p, 2); }

std::string testFigure(const StructureTest& t) {
  return "chi-square " + num(t.chi2) + " on " + std::to_string(t.dof) + " dof, p " + pText(t.pValue);
}

/// The spectrum's points for the plot (the strongest of each group of bins) and its lines.
void spectrum(const std::vector<double>& x, double tsSec, double revPerSample, int maxHarmonic, bool forPlot,
              std::size_t maxLines, std::vector<SpectralLine>& lines, std::vector<double>* cyclesPerRev,
              std::vector<double>* power) {
  std::size_t m = 0;
  const std::vector<double> p = numeric::powerSpectrum(x, m);
  const std::vector<double> bg = spectrumBackground(p);
  lines = findSpectralLines(p, m, x.size(), tsSec, revPerSample, bg, maxLines, kLineFalseAlarm, maxHarmonic);
  if (!forPlot) {
    return;
  }
  const std::size_t step = std::max<std::size_t>(1, p.size() / 512);
  for (std::size_t k = 1; k < p.size(); k += step) {
    double mx = 0.0;
    for (std::size_t j = k; j < std::min(p.size(), k + step); ++j) {
      mx = std::max(mx, bg[j] > 0.0 ? p[j] / bg[j] : 0.0);
    }
    const double f = static_cast<double>(k) / static_cast<double>(m);
    cyclesPerRev->push_back(revPerSample > 0.0 ? f / revPerSample : 0.0);
    power->push_back(mx);
  }
}

}  // namespace

std::string describeLine(const SpectralLine& l, bool inHz, int pulsesPerRev) {
  std::ostringstream o;
  o.precision(4);
  if (inHz) {
    o << l.hz << " Hz (" << l.perRevolution << " cycles/rev)";
  } else {
    o << l.perRevolution << " cycles/rev (" << l.hz << " Hz)";
  }
  o.precision(3);
  o << ", power x" << l.aboveBackground << " the background (false alarm " << l.falseAlarm << ")";
  if (l.harmonic > 0) {
    if (l.aliased) {
      o << ": the alias of " << l.harmonic << " x the revolution frequency (" << l.harmonic
        << " cycles/rev, folded by the sampling at Ts)";
    } else {
      o << ": " << l.harmonic << " x the revolution frequency";
    }
    if (pulsesPerRev > 0 && l.harmonic % pulsesPerRev == 0) {
      o << ", a multiple of the pulse frequency: the counts' quantisation pattern";
    }
  }
  return o.str();
}

Location locate(const Observations& obs, const Evaluation& ev) {
  Location loc;
  const std::size_t n = obs.size();
  if (n == 0) {
    return loc;
  }
  const int P = obs.pulsesPerRev;
  // the statistic: each sample's error less the model's own expectation for it (its entropy), so
  // a jitter model's higher but expected error near a pulse edge is not "structure"
  std::vector<double> x = ev.nll;
  if (ev.entropy.size() == n) {
    for (std::size_t i = 0; i < n; ++i) {
      x[i] -= ev.entropy[i];
    }
  }
  {
    const double lo = obs.t.front() - obs.tsSec;
    const double hi = obs.t.back();
    const auto idx = binIndex(obs.t, lo, hi, kTimeBins);
    loc.byTime = binBy(idx, ev.nll, lo, hi, kTimeBins);
    loc.tests.push_back(meanByBinTest("time", x, idx, kTimeBins));
  }
  {
    std::vector<double> a = ev.speedRpm;
    if (obs.hasRef()) {
      a = obs.refRpm;
    }
    std::transform(a.begin(), a.end(), a.begin(), [](double v) { return std::fabs(v); });
    const double wLo = *std::min_element(a.begin(), a.end());
    const double wHi = *std::max_element(a.begin(), a.end()) + kSpeedRangePadRpm;
    const auto idx = binIndex(a, wLo, wHi, kSpeedBins);
    loc.bySpeed = binBy(idx, ev.nll, wLo, wHi, kSpeedBins);
    loc.tests.push_back(meanByBinTest("speed", x, idx, kSpeedBins));
  }
  {
    std::vector<int> idx(n);
    for (std::size_t i = 0; i < n; ++i) {
      idx[i] = static_cast<int>(std::clamp<std::int64_t>(ev.pulseIndex[i], 0, P - 1));
    }
    loc.byPulse = binBy(idx, ev.nll, -0.5, P - 0.5, P);
    loc.tests.push_back(meanByBinTest("wheel phase", x, idx, P));
  }
  {
    const double spacing = 360.0 / P;
    std::vector<double> phi(n);
    for (std::size_t i = 0; i < n; ++i) {
      phi[i] = ev.phiRemFrac[i] * spacing;
    }
    const auto idx = binIndex(phi, 0.0, spacing, kPhiRemBins);
    loc.byPhiRem = binBy(idx, ev.nll, 0.0, spacing, kPhiRemBins);
    loc.tests.push_back(meanByBinTest("phi_rem", x, idx, kPhiRemBins));
  }
  // pulse k's nominal angle ahead of the wheel's position at the first sample's start boundary
  for (int k = 0; k < P; ++k) {
    const double ahead = std::fmod(k - ev.startAngle, static_cast<double>(P));
    loc.pulseAngleDeg.push_back((ahead < 0.0 ? ahead + P : ahead) * 360.0 / P);
  }
  // the worst samples
  {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    const std::size_t k = std::min(kWorstSamples, n);
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(),
                      [&](std::size_t a, std::size_t b) { return ev.nll[a] > ev.nll[b]; });
    double worstSum = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
      const std::size_t s = order[i];
      loc.worst.push_back(WorstSample{s, obs.t[s], obs.counts[s], ev.predicted[s], ev.nll[s]});
      worstSum += ev.nll[s];
    }
    const double total = std::accumulate(ev.nll.begin(), ev.nll.end(), 0.0);
    loc.worstShare = total > 0.0 ? worstSum / total : 0.0;
    loc.concentrated = total > kConcentratedTotalNats && loc.worstShare >= kConcentratedShare && n > 2 * kWorstSamples;
  }

  // spectra: the count residual in cycles per revolution, the wheel angle error in Hz
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = static_cast<double>(obs.counts[i]) - ev.predicted[i];
  }
  double meanRpm = 0.0;
  for (double w : ev.speedRpm) {
    meanRpm += std::fabs(w);
  }
  meanRpm /= static_cast<double>(n);
  const double revPerSample = meanRpm / 60.0 * obs.tsSec;
  spectrum(r, obs.tsSec, revPerSample, 2 * P, true, kMaxLines, loc.lines, &loc.spectrumCyclesPerRev,
           &loc.spectrumPower);
  if (ev.predictedPulses.size() == n) {
    // the residual against the model's prediction, so the model's passes (a jitter moves the
    // path's passes exactly where a count flips)
    loc.pulseTie = pulseTieTest(r, {}, ev.predictedPulses, ev.predictedStart, P);
  }
  {
    // the cumulative count residual, its linear trend removed (a speed oscillation in time moves
    // the angle at its own frequency; the count residual shows it only through the counts'
    // quantisation pattern)
    std::vector<double> c(n);
    double acc = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      acc += r[i];
      c[i] = acc;
    }
    double st = 0.0, sc = 0.0, stt = 0.0, stc = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double ti = static_cast<double>(i);
      st += ti;
      sc += c[i];
      stt += ti * ti;
      stc += ti * c[i];
    }
    const double dn = static_cast<double>(n);
    const double den = dn * stt - st * st;
    const double slope = den > 0.0 ? (dn * stc - st * sc) / den : 0.0;
    const double icpt = (sc - slope * st) / dn;
    for (std::size_t i = 0; i < n; ++i) {
      c[i] -= icpt + slope * static_cast<double>(i);
    }
    spectrum(c, obs.tsSec, revPerSample, 2 * P, false, 3, loc.angleLines, nullptr, nullptr);
  }

  // words: every breakdown that fails its test, with the figure
  std::ostringstream o;
  o.precision(3);
  const double total = std::accumulate(ev.nll.begin(), ev.nll.end(), 0.0) / static_cast<double>(n);
  if (ev.outsideFraction <= 0.0 && total < kPredictsEveryNll) {
    loc.summary = "the model predicts every count";
    return loc;
  }
  std::vector<std::string> parts;
  std::vector<std::string> clean;
  std::vector<std::string> untested;
  for (const StructureTest& t : loc.tests) {
    if (!t.tested) {
      untested.push_back(t.breakdown);
      continue;
    }
    if (!t.structured) {
      clean.push_back(t.breakdown + " (" + testFigure(t) + ")");
      continue;
    }
    o.str("");
    if (t.breakdown == "wheel phase") {
      const Bin& b = loc.byPulse[t.worstBin];
      o << "errors are tied to the wheel phase (" << testFigure(t) << "): worst at pulse " << t.worstBin << " ("
        << b.meanError << " vs " << total << " nats on average; pulse " << t.worstBin << " sits "
        << loc.pulseAngleDeg[t.worstBin] << " deg ahead of the wheel at the log's first sample boundary)";
    } else if (t.breakdown == "time") {
      const Bin& b = loc.byTime[t.worstBin];
      o << "errors change over time (" << testFigure(t) << "): worst at " << b.lo << " .. " << b.hi << " s ("
        << b.meanError << " vs " << total << " nats)";
      const auto& bt = loc.byTime;
      const double edges = (bt.front().meanError + bt.back().meanError) / 2.0;
      const double centre = (bt[bt.size() / 2].meanError + bt[bt.size() / 2 - 1].meanError) / 2.0;
      if (edges > kEdgeGrowthFactor * centre + kEdgeGrowthNats) {
        o << "; they grow toward both ends of the log (a constant speed fits only the middle)";
      }
    } else if (t.breakdown == "speed") {
      const Bin& b = loc.bySpeed[t.worstBin];
      o << "errors depend on the speed (" << testFigure(t) << "): worst at " << b.lo << " .. " << b.hi << " rpm ("
        << b.meanError << " vs " << total << " nats)";
    } else {
      const Bin& b = loc.byPhiRem[t.worstBin];
      o << "errors depend on phi_rem (" << testFigure(t) << "): worst at " << b.lo << " .. " << b.hi << " deg ("
        << b.meanError << " vs " << total << " nats)";
      const Bin& first = loc.byPhiRem.front();
      const Bin& last = loc.byPhiRem.back();
      if (t.worstBin == 0 || t.worstBin + 1 == loc.byPhiRem.size() ||
          (first.samples + last.samples > 0 &&
           std::max(first.meanError, last.meanError) >= kPhiRemEdgeShare * b.meanError)) {
        o << ", near 0 or 360/P (the paper's Fig. 8: counts N-1 and N+2)";
      }
    }
    parts.push_back(o.str());
  }
  if (loc.pulseTie.tied) {
    const PulseTieTest& t = loc.pulseTie;
    o.str("");
    o << "the count residual follows pulse " << t.pulse << " (score test against the passes of each pulse: z = " << t.z
      << ", p = " << t.pValue << " over " << P << " pulses): mean residual " << t.meanHigh
      << " in samples where it passes " << t.passesHigh << " times or more, " << t.meanLow << " elsewhere; pulse "
      << t.pulse << " sits " << loc.pulseAngleDeg[static_cast<std::size_t>(t.pulse)]
      << " deg ahead of the wheel at the first sample boundary";
    parts.push_back(o.str());
  }
  for (const SpectralLine& l : loc.lines) {
    if (l.harmonic > 0) {
      parts.push_back("the count residual has a line at " + describeLine(l, false, P));
      break;
    }
  }
  if (loc.concentrated) {
    o.str("");
    o << "the error sits in a few samples: the " << loc.worst.size() << " worst carry " << loc.worstShare * 100.0
      << " % of it (listed below)";
    parts.push_back(o.str());
  }
  auto join = [](const std::vector<std::string>& v, const char* sep) {
    std::string s;
    for (const auto& e : v) {
      s += (s.empty() ? "" : sep) + e;
    }
    return s;
  };
  if (parts.empty()) {
    o.str("");
    o << "no breakdown shows structure at p < " << kStructurePValue << " (" << ev.outsideFraction * 100.0
      << " % of samples outside the predicted set)";
    parts.push_back(o.str());
  }
  std::string s = join(parts, "; ");
  if (!clean.empty()) {
    s += "; no structure by " + join(clean, ", by ");
  }
  if (!untested.empty()) {
    s += "; not tested (one value only): " + join(untested, ", ");
  }
  loc.summary = s;
  return loc;
}

}  // namespace rwtacho::analysis
