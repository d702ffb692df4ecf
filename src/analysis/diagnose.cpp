#include "rwtacho/analysis/diagnose.hpp"

#include <algorithm>
#include <atomic>
#include <thread>
#include <cmath>
#include <numeric>
#include <sstream>
#include <chrono>
#include <mutex>
#include <cstdio>
#include <cstdlib>

#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/model_term.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/numeric/fft.hpp"

namespace rwtacho::analysis {

namespace {

constexpr double kOutsideNll = 6.907755278982137;  // log(1000): probability below 1e-3
// Prescreen of long logs (analyzeOnce): above this many samples every candidate is first tried on
// a central block of kPrescreenSamples; the kPrescreenKeep best by log-likelihood gain (and any
// within kPrescreenGainFraction of the best gain) go on to the screen block.
constexpr std::size_t kPrescreenAboveSamples = 12'000;
constexpr std::size_t kPrescreenSamples = 1'000;
constexpr std::size_t kPrescreenKeep = 3;
constexpr double kPrescreenGainFraction = 0.25;

std::vector<Bin> binBy(const std::vector<double>& key, const std::vector<double>& nll, double lo, double hi, int nBins) {
  std::vector<Bin> bins(static_cast<std::size_t>(nBins));
  const double w = (hi - lo) / nBins;
  for (int i = 0; i < nBins; ++i) {
    bins[static_cast<std::size_t>(i)].lo = lo + w * i;
    bins[static_cast<std::size_t>(i)].hi = lo + w * (i + 1);
  }
  if (!(w > 0.0)) {
    return bins;
  }
  for (std::size_t n = 0; n < key.size(); ++n) {
    int i = static_cast<int>(std::floor((key[n] - lo) / w));
    i = std::clamp(i, 0, nBins - 1);
    Bin& b = bins[static_cast<std::size_t>(i)];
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

std::string names(const std::vector<std::string>& v) {
  if (v.empty()) {
    return "paper";
  }
  std::string s = "paper";
  for (const auto& x : v) {
    s += " + " + x;
  }
  return s;
}

std::vector<std::string> termNames(const Engine& e) {
  std::vector<std::string> v;
  for (const auto& t : e.terms()) {
    v.push_back(t->effect().name());
  }
  return v;
}

std::size_t registryIndex(const std::string& name) {
  const auto& all = effects::allEffects();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i]->name() == name) {
      return i;
    }
  }
  return all.size();
}

double bic(const Evaluation& ev, int dof, std::size_t n) {
  return 2.0 * ev.meanNll * static_cast<double>(n) + dof * std::log(static_cast<double>(std::max<std::size_t>(n, 2)));
}

// Excess of the error over the model's own noise floor, nats per sample.
double excess(const Evaluation& ev) { return std::max(0.0, ev.meanNll - std::max(ev.noiseFloor, 0.0)); }

}  // namespace

Location locate(const Observations& obs, const Evaluation& ev) {
  Location loc;
  const std::size_t n = obs.size();
  if (n == 0) {
    return loc;
  }
  loc.byTime = binBy(obs.t, ev.nll, obs.t.front() - obs.tsSec, obs.t.back(), 20);
  double wLo = *std::min_element(ev.speedRpm.begin(), ev.speedRpm.end());
  double wHi = *std::max_element(ev.speedRpm.begin(), ev.speedRpm.end());
  if (obs.hasRef()) {
    std::vector<double> a(obs.refRpm.size());
    std::transform(obs.refRpm.begin(), obs.refRpm.end(), a.begin(), [](double v) { return std::fabs(v); });
    wLo = *std::min_element(a.begin(), a.end());
    wHi = *std::max_element(a.begin(), a.end());
    loc.bySpeed = binBy(a, ev.nll, wLo, wHi + 1e-9, 10);
  } else {
    loc.bySpeed = binBy(ev.speedRpm, ev.nll, wLo, wHi + 1e-9, 10);
  }
  std::vector<double> pulse(n);
  for (std::size_t i = 0; i < n; ++i) {
    pulse[i] = static_cast<double>(ev.pulseIndex[i]);
  }
  loc.byPulse = binBy(pulse, ev.nll, -0.5, obs.pulsesPerRev - 0.5, obs.pulsesPerRev);
  const double spacing = 360.0 / obs.pulsesPerRev;
  std::vector<double> phi(n);
  for (std::size_t i = 0; i < n; ++i) {
    phi[i] = ev.phiRemFrac[i] * spacing;
  }
  loc.byPhiRem = binBy(phi, ev.nll, 0.0, spacing, 10);

  // spectrum of the count residual, in cycles per revolution
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = static_cast<double>(obs.counts[i]) - ev.predicted[i];
  }
  std::size_t m = 0;
  const std::vector<double> p = numeric::powerSpectrum(r, m);
  double meanRpm = 0.0;
  for (double w : ev.speedRpm) {
    meanRpm += std::fabs(w);
  }
  meanRpm /= static_cast<double>(n);
  const double revPerSample = meanRpm / 60.0 * obs.tsSec;
  double meanPower = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) {
    meanPower += p[k];
  }
  meanPower /= static_cast<double>(std::max<std::size_t>(p.size() - 1, 1));
  const std::size_t step = std::max<std::size_t>(1, p.size() / 512);
  for (std::size_t k = 1; k < p.size(); k += step) {
    double mx = 0.0;
    for (std::size_t j = k; j < std::min(p.size(), k + step); ++j) {
      mx = std::max(mx, p[j]);
    }
    const double f = static_cast<double>(k) / static_cast<double>(m);
    loc.spectrumCyclesPerRev.push_back(revPerSample > 0.0 ? f / revPerSample : 0.0);
    loc.spectrumPower.push_back(meanPower > 0.0 ? mx / meanPower : 0.0);
  }
  std::vector<std::size_t> idx;
  for (std::size_t k = 2; k + 1 < p.size(); ++k) {
    if (p[k] > p[k - 1] && p[k] >= p[k + 1] && meanPower > 0.0 && p[k] > 20.0 * meanPower) {
      idx.push_back(k);
    }
  }
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p[a] > p[b]; });
  for (std::size_t i = 0; i < idx.size() && i < 5; ++i) {
    const double f = static_cast<double>(idx[i]) / static_cast<double>(m);
    loc.lines.push_back(SpectralLine{f, f / obs.tsSec, revPerSample > 0.0 ? f / revPerSample : 0.0, p[idx[i]] / meanPower});
  }

  // spectrum of the wheel angle error: the cumulative count residual, its linear trend removed
  // (a speed oscillation in time moves the angle at its own frequency; the count residual shows
  // it only through the counts' quantisation pattern)
  {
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
    std::size_t ma = 0;
    const std::vector<double> pa = numeric::powerSpectrum(c, ma);
    double meanA = 0.0;
    for (std::size_t k = 1; k < pa.size(); ++k) {
      meanA += pa[k];
    }
    meanA /= static_cast<double>(std::max<std::size_t>(pa.size() - 1, 1));
    std::vector<std::size_t> ia;
    for (std::size_t k = 2; k + 1 < pa.size(); ++k) {
      if (pa[k] > pa[k - 1] && pa[k] >= pa[k + 1] && meanA > 0.0 && pa[k] > 20.0 * meanA) {
        ia.push_back(k);
      }
    }
    std::sort(ia.begin(), ia.end(), [&](std::size_t a, std::size_t b) { return pa[a] > pa[b]; });
    for (std::size_t i = 0; i < ia.size() && i < 3; ++i) {
      const double f = static_cast<double>(ia[i]) / static_cast<double>(ma);
      loc.angleLines.push_back(
          SpectralLine{f, f / obs.tsSec, revPerSample > 0.0 ? f / revPerSample : 0.0, pa[ia[i]] / meanA});
    }
  }

  // words
  std::ostringstream o;
  o.precision(3);
  const double total = std::accumulate(ev.nll.begin(), ev.nll.end(), 0.0) / static_cast<double>(n);
  if (ev.outsideFraction <= 0.0 && total < 1e-3) {
    o << "the model predicts every count";
    loc.summary = o.str();
    return loc;
  }
  // phi_rem: edges (first and last bin) vs middle
  const Bin& first = loc.byPhiRem.front();
  const Bin& last = loc.byPhiRem.back();
  double middle = 0.0;
  std::size_t midN = 0;
  for (std::size_t i = 2; i + 2 < loc.byPhiRem.size(); ++i) {
    middle += loc.byPhiRem[i].meanError * static_cast<double>(loc.byPhiRem[i].samples);
    midN += loc.byPhiRem[i].samples;
  }
  middle = midN > 0 ? middle / static_cast<double>(midN) : 0.0;
  std::vector<std::string> parts;
  if ((first.meanError + last.meanError) > 4.0 * middle + 1e-3 && (first.samples + last.samples) > 0) {
    parts.push_back("errors concentrate where phi_rem is near 0 or 360/P (the paper's Fig. 8: counts N-1 and N+2)");
  }
  // phase: max pulse bin vs mean
  double maxPulse = 0.0;
  std::size_t worst = 0;
  for (std::size_t i = 0; i < loc.byPulse.size(); ++i) {
    if (loc.byPulse[i].meanError > maxPulse) {
      maxPulse = loc.byPulse[i].meanError;
      worst = i;
    }
  }
  if (maxPulse > 3.0 * total + 1e-3) {
    o.str("");
    o << "errors are tied to the wheel phase: worst at pulse " << worst << " (" << maxPulse << " vs " << total
      << " nats on average)";
    parts.push_back(o.str());
  }
  // time: trend
  const auto& bt = loc.byTime;
  if (bt.size() >= 4) {
    const double edges = (bt.front().meanError + bt.back().meanError) / 2.0;
    const double centre = (bt[bt.size() / 2].meanError + bt[bt.size() / 2 - 1].meanError) / 2.0;
    if (edges > 3.0 * centre + 1e-3) {
      parts.push_back("errors grow toward both ends of the log (a constant speed fits only the middle)");
    }
  }
  for (const SpectralLine& l : loc.lines) {
    const double k = std::round(l.perRevolution);
    if (k >= 1.0 && std::fabs(l.perRevolution - k) < 0.02 * std::max(1.0, k)) {
      o.str("");
      o << "the count residual has a line at " << l.perRevolution << " cycles per revolution";
      parts.push_back(o.str());
      break;
    }
  }
  if (parts.empty()) {
    o.str("");
    o << "errors are spread over time, speed and phase (" << ev.outsideFraction * 100.0
      << " % of samples outside the predicted set)";
    parts.push_back(o.str());
  }
  std::string s;
  for (const auto& x : parts) {
    s += (s.empty() ? "" : "; ") + x;
  }
  loc.summary = s;
  return loc;
}

namespace {

SpeedCheck speedCheck(const Observations& obs, const Evaluation& ev, double thetaEDeg) {
  SpeedCheck sc;
  sc.againstReference = obs.hasRef();
  sc.oneCountRpm = model::oneCountRpm(obs.pulsesPerRev, obs.tsSec);
  sc.thetaEDeg = thetaEDeg;
  sc.misplacementRpm = model::misplacementSpeedErrorRpm(thetaEDeg, obs.tsSec);
  const std::size_t n = obs.size();
  double s = 0.0;
  double s2 = 0.0;
  std::size_t in12 = 0;
  std::size_t in21 = 0;
  std::size_t in30 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double wM = model::measuredRpm(static_cast<double>(obs.counts[i]), obs.pulsesPerRev, obs.tsSec);
    // the reference for a sample is its mean speed: the mean of the instantaneous values at its two ends
    double w = std::fabs(ev.speedRpm[i]);
    if (obs.hasRef()) {
      const double prev = i > 0 ? std::fabs(obs.refRpm[i - 1]) : std::fabs(obs.refRpm[i]);
      w = 0.5 * (prev + std::fabs(obs.refRpm[i]));
    }
    const double e = wM - w;
    s += e;
    s2 += e * e;
    sc.maxAbsErrorRpm = std::max(sc.maxAbsErrorRpm, std::fabs(e));
    const double tol = 1e-9 * sc.oneCountRpm;
    in12 += model::speedBoundsIdeal(wM, obs.pulsesPerRev, obs.tsSec).contains(w) || std::fabs(e) <= sc.oneCountRpm + tol ? 1U : 0U;
    in21 += std::fabs(e) <= 3.0 * sc.oneCountRpm + tol ? 1U : 0U;
    in30 += std::fabs(e) <= sc.oneCountRpm + sc.misplacementRpm + tol ? 1U : 0U;
  }
  const double dn = static_cast<double>(std::max<std::size_t>(n, 1));
  sc.meanErrorRpm = s / dn;
  sc.rmsErrorRpm = std::sqrt(s2 / dn);
  sc.withinEq12 = static_cast<double>(in12) / dn;
  sc.withinEq21 = static_cast<double>(in21) / dn;
  sc.withinEq30 = static_cast<double>(in30) / dn;
  return sc;
}

std::vector<std::unique_ptr<effects::ModelTerm>> userTerms(const AnalyzeOptions& opt, std::string& err) {
  std::vector<std::unique_ptr<effects::ModelTerm>> terms;
  for (const auto& spec : opt.userEffects) {
    const effects::Effect* e = nullptr;
    err = effects::resolve(spec, e);
    if (!err.empty()) {
      return {};
    }
    auto t = e->makeTerm();
    if (!t) {
      err = "effect '" + spec.name + "' has no analysis model";
      return {};
    }
    for (const auto& other : terms) {
      if (other->effect().name() == spec.name) {
        err = "effect '" + spec.name + "' given twice";
        return {};
      }
    }
    err = t->setFixed(spec.params);
    if (!err.empty()) {
      return {};
    }
    terms.push_back(std::move(t));
  }
  return terms;
}

double thetaEOf(const Engine& e) {
  for (const auto& t : e.terms()) {
    if (t->effect().name() == "nonuniformity") {
      for (const auto& p : t->fitted(e)) {
        if (p.key == "theta_e") {
          return p.value;
        }
      }
    }
  }
  return 0.0;
}

struct Tried {
  Candidate c;
  std::unique_ptr<Engine> engine;
  Evaluation eval;
};

Tried tryCandidate(const Engine& current, const Evaluation& currentEval, const effects::Effect* e,
                   bool withNoiseFloor = false) {
  Tried out;
  out.c.effect = e->name();
  if (!e->makeTerm()->identifiable(current)) {
    // nothing to fit: the log cannot show this effect (its delta BIC is the penalty alone)
    out.c.error = currentEval.meanNll;
    out.c.extraDof = 1;
    out.c.deltaBic = -std::log(static_cast<double>(std::max<std::size_t>(current.observations().size(), 2)));
    out.c.identifiable = false;
    out.c.evidence = "not identifiable in this log (e.g. a clock error needs ref_rpm: without it, it is the same as "
                     "a slightly different speed)";
    return out;
  }
  auto terms = current.cloneTerms();
  auto term = e->makeTerm();
  terms.push_back(std::move(term));
  auto eng = current.fork(std::move(terms));
  eng->fitAll();
  Evaluation ev = eng->evaluate(withNoiseFloor);
  {
    // When the current model's path is full of unexplained slips, or the model predicts almost
    // nothing, its fitted state is a poor start for a candidate (missed pulses, a counter wrap,
    // a debounce): fit that candidate from scratch as well and keep the better.
    std::int64_t lost = 0;
    std::int64_t extra = 0;
    current.slipCounts(lost, extra);
    const bool manySlips = static_cast<double>(lost + extra) > 0.005 * static_cast<double>(current.observations().size());
    const bool broken = currentEval.outsideFraction > 0.2;  // most counts are not even nearly predicted
    if (manySlips || broken) {
      auto fresh = std::make_unique<Engine>(current.observations());
      fresh->setTerms(current.cloneTerms());
      auto t2 = fresh->cloneTerms();
      t2.push_back(e->makeTerm());
      fresh->setTerms(std::move(t2));
      fresh->fitAll();
      Evaluation ev2 = fresh->evaluate(withNoiseFloor);
      if (ev2.meanNll < ev.meanNll) {
        eng = std::move(fresh);
        ev = ev2;
      }
    }
  }
  out.eval = ev;
  const std::size_t n = current.observations().size();
  const int dof0 = current.degreesOfFreedom();
  const int dof1 = eng->degreesOfFreedom();
  out.c.error = ev.meanNll;
  out.c.extraDof = dof1 - dof0;
  out.c.deltaBic = bic(currentEval, dof0, n) - bic(ev, dof1, n);
  const effects::ModelTerm& added = *eng->terms().back();
  out.c.identifiable = true;
  out.c.params = added.fitted(*eng);
  out.c.evidence = added.evidence(*eng);
  out.engine = std::move(eng);
  return out;
}

}  // namespace

namespace {
std::string analyzeOnce(const Observations& obs, const AnalyzeOptions& opt, AnalysisResult& out);
}  // namespace

std::string analyze(const Observations& obs, const AnalyzeOptions& opt, AnalysisResult& out) {
  std::string err = analyzeOnce(obs, opt, out);
  out.refInLog = obs.hasRef();
  std::size_t accepted = 0;
  for (const Step& st : out.steps) {
    accepted += st.added.empty() ? 0U : 1U;
  }
  // A clean answer with the reference (one effect, explained) stands. Otherwise ask the counts
  // alone: a reference that does not describe the wheel shows up as needing several effects (or
  // none fitting) where the counts alone need one.
  if (!err.empty() || !obs.hasRef() || !opt.diagnose || !out.failure || (out.explained && accepted <= 1)) {
    return err;
  }
  Observations countsOnly = obs;
  countsOnly.refRpm.clear();
  AnalysisResult alt;
  err = analyzeOnce(countsOnly, opt, alt);
  if (!err.empty()) {
    return "";
  }
  const double n = static_cast<double>(std::max<std::size_t>(obs.size(), 2));
  const double bicRef = 2.0 * n * out.final.meanNll + out.finalDof * std::log(n);
  const double bicAlt = 2.0 * n * alt.final.meanNll + alt.finalDof * std::log(n);
  // Only when the counts alone need an effect too: if they fit the bare paper model while the
  // reference disagrees, the reference is what shows the effect (a clock error, a counter wrap)
  // and dropping it would hide it.
  if (alt.failure && bicAlt + opt.acceptDeltaBic < bicRef) {
    std::ostringstream o;
    o.precision(4);
    o << "ref_rpm was not used: with it the best model is " << names(out.finalModel) << " (error "
      << out.final.meanNll << ", " << out.finalDof << " parameters), from the counts alone it is "
      << names(alt.finalModel) << " (error " << alt.final.meanNll << ", " << alt.finalDof
      << " parameters), better by BIC " << (bicRef - bicAlt)
      << ". A reference sampled at the sample instants cannot follow a speed that varies within a "
         "sample (a fast ripple aliases into it), or it is not the true speed";
    alt.refNote = o.str();
    alt.refInLog = true;
    alt.verdict = alt.verdict + " (ref_rpm not used: see the note)";
    out = std::move(alt);
  }
  return "";
}

namespace {

/// Phase timing (AnalyzeOptions::timing) and progress reports (AnalyzeOptions::progress).
struct PhaseTimer {
  explicit PhaseTimer(const AnalyzeOptions& o) : opt(o) {}
  const AnalyzeOptions& opt;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point t0 = start;
  std::mutex lock;
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  void mark(const char* what) {
    if (opt.timing) {
      const auto t = std::chrono::steady_clock::now();
      std::fprintf(stderr, "timing: %-28s %8.3f s\n", what, std::chrono::duration<double>(t - t0).count());
      t0 = t;
    }
  }
  /// A phase begins (or a candidate of it ended): one progress report.
  void report(const std::string& phase, const std::string& candidate = "", std::size_t done = 0,
              std::size_t total = 0, double phaseStartSec = 0.0) {
    if (!opt.progress) {
      return;
    }
    Progress p;
    p.phase = phase;
    p.candidate = candidate;
    p.done = done;
    p.total = total;
    p.elapsedSec = elapsed();
    if (done > 0 && total >= done) {
      // the candidates so far took this long each; the rest run on the same threads
      p.phaseLeftSec = (p.elapsedSec - phaseStartSec) / static_cast<double>(done) * static_cast<double>(total - done);
    }
    const std::lock_guard<std::mutex> g(lock);
    opt.progress(p);
  }
};

/// Threads for the candidate fits: the option, or every core.
unsigned candidateThreads(const AnalyzeOptions& opt) {
  const unsigned cores = std::max(1U, std::thread::hardware_concurrency());
  return opt.threads == 0 ? cores : opt.threads;
}

/// A screened candidate's delta BIC on the whole log's scale: its gain in log-likelihood per
/// sample on the block, times the whole log's length, less the whole log's BIC penalty.
double scaleScreenedDeltaBic(double deltaBicScreen, int extraDof, std::size_t screenSamples, std::size_t n) {
  const double gainScreen = deltaBicScreen + extraDof * std::log(static_cast<double>(std::max<std::size_t>(screenSamples, 2)));
  return gainScreen * static_cast<double>(n) / static_cast<double>(screenSamples) -
         extraDof * std::log(static_cast<double>(std::max<std::size_t>(n, 2)));
}

std::string analyzeOnce(const Observations& obs, const AnalyzeOptions& opt, AnalysisResult& out) {
  PhaseTimer timer(opt);
  timer.report("fit the model");
  out = AnalysisResult{};
  out.samples = obs.size();
  out.pulsesPerRev = obs.pulsesPerRev;
  out.tsSec = obs.tsSec;
  out.hasRef = obs.hasRef();
  std::string err;
  auto terms = userTerms(opt, err);
  if (!err.empty()) {
    return err;
  }
  auto current = std::make_unique<Engine>(obs);
  current->setTerms(std::move(terms));
  current->fitAll();
  timer.mark("fit the model");
  Evaluation ev = current->evaluate(true);
  timer.mark("evaluate");
  out.model = termNames(*current);
  out.initial = ev;
  out.initialDof = current->degreesOfFreedom();
  for (const auto& t : current->terms()) {
    for (const auto& p : t->fitted(*current)) {
      out.initialParams.push_back(p);
    }
  }
  out.where = locate(obs, ev);
  out.t = obs.t;
  out.counts.assign(obs.counts.begin(), obs.counts.end());
  out.predictedInitial = ev.predicted;
  out.nllInitial = ev.nll;
  out.failure = excess(ev) > 0.01 || ev.outsideFraction > 0.001;

  const std::size_t n = obs.size();
  if (opt.diagnose) {
    // a long log screens the candidates on a central block, then refits the best on all of it
    const bool screen = n > opt.screenAboveSamples && n > opt.screenSamples;
    for (int stepNo = 0; stepNo < opt.maxSteps; ++stepNo) {
      Step step;
      step.model = termNames(*current);
      step.errorBefore = ev.meanNll;
      step.outsideBefore = ev.outsideFraction;
      step.noiseFloorBefore = ev.noiseFloor;
      std::unique_ptr<Engine> screenEngine;
      Evaluation screenEval;
      if (screen) {
        const std::size_t first = (n - opt.screenSamples) / 2;
        screenEngine = std::make_unique<Engine>(obs.slice(first, opt.screenSamples));
        screenEngine->setTerms(current->cloneTerms());
        timer.report("step " + std::to_string(stepNo + 1) + ": fit the screen block");
        screenEngine->fitAll();
        screenEval = screenEngine->evaluate(false);
        timer.mark("screen block: fit");
      }
      const Engine& base = screen ? *screenEngine : *current;
      const Evaluation& baseEval = screen ? screenEval : ev;
      std::vector<const effects::Effect*> todo;
      for (const effects::Effect* e : effects::allEffects()) {
        bool present = false;
        for (const auto& name : step.model) {
          present = present || name == e->name();
        }
        if (!present && e->makeTerm()) {
          todo.push_back(e);
        }
      }
      // the candidates are independent (each fits its own copy of the model): try them on all
      // cores; the results do not depend on the order or the number of threads
      auto tryAll = [&](const Engine& on, const Evaluation& onEval, const std::vector<const effects::Effect*>& list,
                        std::vector<Tried>& tried, const std::string& phase) {
        std::atomic<std::size_t> next{0};
        std::atomic<std::size_t> finished{0};
        const double phaseStart = timer.elapsed();
        timer.report(phase, "", 0, list.size(), phaseStart);
        auto worker = [&] {
          for (std::size_t i = next.fetch_add(1); i < list.size(); i = next.fetch_add(1)) {
            const auto c0 = std::chrono::steady_clock::now();
            tried[i] = tryCandidate(on, onEval, list[i]);
            if (opt.timing) {
              std::fprintf(stderr, "timing:   candidate %-18s %8.3f s\n", list[i]->name().c_str(),
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
            }
            timer.report(phase, list[i]->name(), finished.fetch_add(1) + 1, list.size(), phaseStart);
          }
        };
        const unsigned hw = candidateThreads(opt);
        std::vector<std::thread> pool;
        for (unsigned t = 1; t < hw; ++t) {
          pool.emplace_back(worker);
        }
        worker();
        for (auto& th : pool) {
          th.join();
        }
        timer.mark("candidates");
      };
      const std::string stepName = "step " + std::to_string(stepNo + 1);
      // A long log first tries every candidate on a small central block (prescreen): only the
      // most promising go on to the screen block, the others are reported with the small block's
      // figures (scaled like the screen's). Ranked by log-likelihood gain per sample, not BIC, so a
      // many-parameter effect (nonuniformity) is not dropped for its penalty on a short block.
      std::vector<Tried> pruned;
      if (screen && n > kPrescreenAboveSamples && todo.size() > kPrescreenKeep) {
        const std::size_t nPre = std::min(kPrescreenSamples, opt.screenSamples);
        Engine pre(obs.slice((n - nPre) / 2, nPre));
        pre.setTerms(current->cloneTerms());
        pre.fitAll();
        const Evaluation preEval = pre.evaluate(false);
        std::vector<Tried> preTried(todo.size());
        tryAll(pre, preEval, todo, preTried, stepName + ": candidates (prescreen block)");
        std::vector<double> gain(todo.size());
        double bestGain = 0.0;
        for (std::size_t i = 0; i < todo.size(); ++i) {
          const Candidate& c = preTried[i].c;
          gain[i] = c.identifiable ? preEval.meanNll - c.error : -INFINITY;
          bestGain = std::max(bestGain, gain[i]);
        }
        std::vector<std::size_t> order(todo.size());
        std::iota(order.begin(), order.end(), 0U);
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gain[a] > gain[b]; });
        std::vector<const effects::Effect*> kept;
        for (std::size_t r = 0; r < order.size(); ++r) {
          const std::size_t i = order[r];
          if (r < kPrescreenKeep || (bestGain > 0.0 && gain[i] >= kPrescreenGainFraction * bestGain)) {
            kept.push_back(todo[i]);
          } else {
            Tried t = std::move(preTried[i]);
            t.c.deltaBic = scaleScreenedDeltaBic(t.c.deltaBic, t.c.extraDof, nPre, n);
            t.c.screened = true;
            pruned.push_back(std::move(t));
          }
        }
        // the kept ones in the library's order, as without the prescreen
        std::stable_sort(kept.begin(), kept.end(), [](const effects::Effect* a, const effects::Effect* b) {
          return registryIndex(a->name()) < registryIndex(b->name());
        });
        todo = std::move(kept);
      }
      std::vector<Tried> tried(todo.size());
      tryAll(base, baseEval, todo, tried, stepName + ": candidates" + (screen ? " (screen block)" : ""));
      std::stable_sort(tried.begin(), tried.end(), [](const Tried& a, const Tried& b) { return a.c.deltaBic > b.c.deltaBic; });
      // candidates within one unit of delta BIC are tied (no evidence either way): keep the
      // library's order between them, so a tie always reads the same
      for (std::size_t i = 1; i < tried.size(); ++i) {
        for (std::size_t j = i; j > 0 && tried[j - 1].c.deltaBic - tried[j].c.deltaBic < 1.0 &&
                                registryIndex(tried[j].c.effect) < registryIndex(tried[j - 1].c.effect);
             --j) {
          std::swap(tried[j - 1], tried[j]);
        }
      }
      if (screen) {
        // The screen's delta BIC scales with the log's length (the same evidence per sample):
        // report every candidate on the whole log's scale, then refit the most promising on the
        // whole log (the runner-up too when the screen cannot separate them).
        const double scaleUp = static_cast<double>(n) / static_cast<double>(opt.screenSamples);
        for (Tried& t : tried) {
          t.c.deltaBic = scaleScreenedDeltaBic(t.c.deltaBic, t.c.extraDof, opt.screenSamples, n);
          t.c.screened = true;
        }
        for (Tried& t : pruned) {
          tried.push_back(std::move(t));  // already on the whole log's scale
        }
        std::stable_sort(tried.begin(), tried.end(), [](const Tried& a, const Tried& b) { return a.c.deltaBic > b.c.deltaBic; });
        std::size_t refit = 0;
        for (std::size_t i = 0; i < tried.size() && i < 2; ++i) {
          if (tried[i].c.deltaBic <= 0.0 || (i == 1 && tried[0].c.deltaBic - tried[1].c.deltaBic > 2.0 * opt.acceptDeltaBic * scaleUp)) {
            break;
          }
          timer.report("step " + std::to_string(stepNo + 1) + ": refit " + tried[i].c.effect + " on the whole log");
          Tried full = tryCandidate(*current, ev, effects::findEffect(tried[i].c.effect), true);
          tried[i] = std::move(full);
          ++refit;
          timer.mark("refit on the whole log");
        }
        std::stable_sort(tried.begin(), tried.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(refit, tried.size())),
                         [](const Tried& a, const Tried& b) { return a.c.deltaBic > b.c.deltaBic; });
      }
      if (tried.empty()) {
        break;
      }
      for (Tried& t : tried) {
        step.candidates.push_back(t.c);
      }
      if (stepNo == 0) {
        out.errorAfter = tried.front().c.error;
      }
      Tried& best = tried.front();
      const bool accept = best.c.deltaBic > opt.acceptDeltaBic && best.engine->observations().size() == n &&
                          (out.failure || stepNo > 0);
      if (tried.size() > 1) {
        const Candidate& second = tried[1].c;
        if (second.deltaBic > opt.acceptDeltaBic && best.c.deltaBic - second.deltaBic < opt.acceptDeltaBic) {
          std::ostringstream o;
          o << best.c.effect << " and " << second.effect << " explain the data almost equally well (delta BIC "
            << best.c.deltaBic << " vs " << second.deltaBic << ")";
          step.note = o.str();
        }
        // a candidate that needs more parameters but predicts the counts far better (a
        // misplacement pattern against a jitter on a short log): BIC's verdict, said plainly
        for (std::size_t i = 1; i < tried.size(); ++i) {
          const Candidate& c = tried[i].c;
          if (c.deltaBic > opt.acceptDeltaBic && c.extraDof > best.c.extraDof && c.error < 0.5 * best.c.error &&
              best.c.error > 1e-3) {
            std::ostringstream o;
            o << (step.note.empty() ? "" : "; ") << c.effect << " predicts the counts better (error " << c.error
              << " vs " << best.c.error << ") but needs " << c.extraDof << " parameters against "
              << best.c.extraDof << ": BIC prefers " << best.c.effect
              << " on this log; a longer log decides (each parameter costs ln(samples)/2 nats)";
            step.note += o.str();
            break;
          }
        }
      }
      if (!accept) {
        step.errorAfter = ev.meanNll;
        step.outsideAfter = ev.outsideFraction;
        step.noiseFloorAfter = ev.noiseFloor;
        out.steps.push_back(step);
        break;
      }
      step.candidates.front().accepted = true;
      step.added = best.c.effect;
      current = std::move(best.engine);
      ev = best.eval.noiseFloor >= 0.0 ? best.eval : current->evaluate(true);
      timer.mark("evaluate the new model");
      step.errorAfter = ev.meanNll;
      step.outsideAfter = ev.outsideFraction;
      step.noiseFloorAfter = ev.noiseFloor;
      out.steps.push_back(step);
      if (out.missingEffect.empty()) {
        out.missingEffect = step.added;
      }
      if (excess(ev) < 0.005 && ev.outsideFraction < 0.001 && ev.meanNll < 0.02) {
        break;  // at a deterministic model's noise floor: nothing left to explain
      }
      // at a stochastic model's floor another step still runs: a jitter or a loss rate can
      // absorb a deterministic pattern (a misplacement) that a second effect then explains
    }
  }
  out.final = ev;
  out.finalDof = current->degreesOfFreedom();
  out.finalModel = termNames(*current);
  for (const auto& t : current->terms()) {
    out.finalParams.emplace_back(t->effect().name(), t->fitted(*current));
  }
  out.whereFinal = locate(obs, ev);
  timer.mark("locate");
  out.predictedFinal = ev.predicted;
  out.nllFinal = ev.nll;
  out.speedRpmFinal = ev.speedRpm;
  out.speed = speedCheck(obs, ev, thetaEOf(*current));
  bool hasOffsets = false;
  for (const auto& t : current->terms()) {
    hasOffsets = hasOffsets || t->effect().name() == "nonuniformity";
  }
  if (hasOffsets) {
    const double spacing = 360.0 / obs.pulsesPerRev;
    for (std::size_t k = 0; k < current->offsets().size(); ++k) {
      out.offsetsDeg.push_back(current->offsets()[k] * spacing);
      const double e = current->offsetErrors()[k];
      out.offsetErrDeg.push_back(e >= 0.0 ? e * spacing : -1.0);
    }
  }

  // verdict
  std::ostringstream v;
  v.precision(4);
  const double initialExcess = excess(out.initial);
  const double finalExcess = excess(out.final);
  if (!out.failure) {
    v << "the model (" << names(out.model) << ") already explains the log: error " << out.initial.meanNll
      << " nats/sample at its noise floor " << out.initial.noiseFloor << "; no effect is missing";
    if (opt.diagnose && !out.steps.empty() && !out.steps.front().candidates.empty()) {
      v << " (best candidate " << out.steps.front().candidates.front().effect << ", delta BIC "
        << out.steps.front().candidates.front().deltaBic << ", not needed)";
    }
    out.explained = false;
  } else if (!opt.diagnose) {
    v << "the model (" << names(out.model) << ") does not explain the log: error " << out.initial.meanNll
      << " nats/sample against a noise floor of " << out.initial.noiseFloor << "; run with --diagnose";
  } else if (out.missingEffect.empty()) {
    v << "no candidate effect explains the failure (best: "
      << (out.steps.empty() || out.steps.front().candidates.empty() ? std::string("none")
                                                                    : out.steps.front().candidates.front().effect)
      << ", delta BIC below " << opt.acceptDeltaBic << "); the missing effect is not in the library";
    out.explained = false;
  } else {
    out.explained = finalExcess <= std::max(0.1 * initialExcess, 0.01);
    v << "missing effect: " << out.missingEffect;
    for (std::size_t i = 1; i < out.steps.size(); ++i) {
      if (!out.steps[i].added.empty()) {
        v << ", then " << out.steps[i].added;
      }
    }
    v << "; error " << out.initial.meanNll << " -> " << out.final.meanNll << " nats/sample (noise floor "
      << out.final.noiseFloor << ")";
    if (!out.explained) {
      v << "; part of the failure remains unexplained";
    }
  }
  out.verdict = v.str();
  return "";
}

}  // namespace

}  // namespace rwtacho::analysis
