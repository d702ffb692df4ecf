// The debounce's classes of a dead time (src/effects/debounce.cpp): the bound on any trajectory's
// log-likelihood under a dead time (FitContext::logLikelihoodBoundForAccepted, src/analysis/engine.cpp)
// against the fitted likelihood, and the classes it keeps from a cold start.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "debounce.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/params.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

constexpr double kTs = 0.1;
constexpr double kX = 45.37;  // pulses a sample
constexpr double kSd = 0.3;   // the edge jitter, pulse spacings
constexpr std::size_t kN = 300;

an::Observations noReferenceLog(int pulsesPerRev, std::vector<std::int64_t> counts) {
  an::Observations o;
  o.pulsesPerRev = pulsesPerRev;
  o.tsSec = kTs;
  o.counts = std::move(counts);
  for (std::size_t n = 1; n <= o.counts.size(); ++n) {
    o.t.push_back(kTs * static_cast<double>(n));
  }
  return o;
}

// A wheel at x pulses a sample from phase u0 whose pulses each pass off their place by a normal of sd
// spacings (seed 5), then an input that drops an edge closer than tauSpacings (in nominal spacings;
// 0: none) after the last one it accepted: the counts per sample of the accepted edges.
std::vector<std::int64_t> jitteredCounts(double u0, double x, double sd, double tauSpacings, std::size_t n) {
  std::mt19937 rng(5);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> at;
  for (auto j = static_cast<std::int64_t>(u0) - 10; j < static_cast<std::int64_t>(u0 + x * n) + 10; ++j) {
    at.push_back(static_cast<double>(j) + sd * z(rng));  // where pulse j passes, in pulses
  }
  std::sort(at.begin(), at.end());
  std::vector<std::int64_t> counts(n, 0);
  double last = -1e300;
  for (double a : at) {
    if (tauSpacings > 0.0 && a - last < tauSpacings) {
      continue;
    }
    last = a;
    const double s = std::ceil((a - u0) / x);  // the sample whose interval holds it
    if (s >= 1.0 && s <= static_cast<double>(n)) {
      ++counts[static_cast<std::size_t>(s) - 1];
    }
  }
  return counts;
}

// the value written in full (the bound is for the dead time the term holds)
fx::Params param(const std::string& key, double value) {
  std::ostringstream v;
  v.precision(17);
  v << value;
  return fx::Params(std::map<std::string, std::string>{{key, v.str()}});
}

/// An engine on the log with the edge jitter (sd spacings), optionally missed pulses at rate p, and
/// a debounce of a fixed dead time tau (s; 0: its dead time free).
std::unique_ptr<an::Engine> engineWith(const an::Observations& o, double tau, double p = 0.0) {
  auto e = std::make_unique<an::Engine>(o);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(an::makeTerm("edge_jitter"));
  EXPECT_EQ(terms.back()->setFixed(param("sigma", kSd / (kX / kTs))), "");
  if (p > 0.0) {
    terms.push_back(an::makeTerm("missed_pulses"));
    EXPECT_EQ(terms.back()->setFixed(param("p", p)), "");
  }
  terms.push_back(an::makeTerm("debounce"));
  if (tau > 0.0) {
    EXPECT_EQ(terms.back()->setFixed(param("min_spacing", tau)), "");
  }
  e->setTerms(std::move(terms));
  return e;
}

}  // namespace

TEST(DebounceClasses, MostAcceptedIsTheDeadTimesCountInASample) {
  // a sample of 0.1 s under 0.025 s: edges at 0, 0.025, 0.05, 0.075, 0.1 at most
  EXPECT_EQ(fx::deadTimeMostAccepted(1.0, 1.1, 0.025), 5);
  EXPECT_EQ(fx::deadTimeMostAccepted(1.0, 1.1, 0.03), 4);
  EXPECT_EQ(fx::deadTimeMostAccepted(1.0, 1.1, 0.2), 1);
  EXPECT_EQ(fx::deadTimeMostAccepted(1.0, 1.1, 0.0), std::numeric_limits<std::int64_t>::max());
}

TEST(DebounceClasses, TheBoundIsAtLeastTheFittedLikelihoodForEveryDeadTime) {
  // Two 300-sample logs without a reference (45.37 pulses a sample, an edge jitter of 0.3 spacings):
  // one read with no debounce and one through a dead time of 1.5 spacings. Under every dead time from
  // a fifth of a spacing to 5.5 spacings, with and without a slip channel (missed pulses), the bound
  // over every trajectory is at least the likelihood of the cold fit, quick and full, and of the
  // model at the fitted trajectory; the dead times of two spacings and more lie far below the true
  // model's likelihood on the log without a debounce (what lets the fit skip them).
  const double spacing = kTs / kX;
  for (const double logTau : {0.0, 1.5}) {
    const an::Observations o = noReferenceLog(18, jitteredCounts(0.41, kX, kSd, logTau, kN));
    double trueLl = -INFINITY;
    for (const double p : {0.0, 0.01}) {
      for (const double k : {0.2, 0.5, 1.0, 1.5, 2.5, 3.5, 5.5}) {
        const double tau = k * spacing;
        auto e = engineWith(o, tau, p);
        const double bound = fx::deadTimeLikelihoodBound(*e, tau);
        ASSERT_TRUE(std::isfinite(bound)) << "tau " << k;
        e->restartStructure();
        const double quick = e->refitStructureQuick(4);
        EXPECT_LE(quick, bound) << "log tau " << logTau << " p " << p << " tau " << k << " spacings";
        e->restartStructure();
        const double full = e->refitStructure();
        EXPECT_LE(full, bound) << "log tau " << logTau << " p " << p << " tau " << k << " spacings";
        EXPECT_LE(e->logLikelihood(), bound) << "log tau " << logTau << " p " << p << " tau " << k;
        EXPECT_GT(full, -INFINITY);
        if (logTau == 0.0 && p == 0.0 && k == 0.5) {
          trueLl = full;
        }
        if (logTau == 0.0 && p == 0.0 && k >= 2.0) {
          EXPECT_LT(bound, trueLl - 100.0) << "tau " << k << " spacings";
        }
      }
    }
  }
}

TEST(DebounceClasses, TheEngineHasNoBoundWithoutAFilterOrWithACounter) {
  const an::Observations o = noReferenceLog(18, jitteredCounts(0.41, kX, kSd, 0.0, kN));
  an::Engine plain(o);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(an::makeTerm("edge_jitter"));
  plain.setTerms(std::move(terms));
  EXPECT_EQ(fx::deadTimeLikelihoodBound(plain, 0.5 * kTs / kX), INFINITY);
  auto counted = engineWith(o, 0.5 * kTs / kX);
  auto t = counted->cloneTerms();
  t.push_back(an::makeTerm("counter_width"));
  EXPECT_EQ(t.back()->setFixed(param("bits", 8)), "");
  counted->setTerms(std::move(t));
  EXPECT_EQ(fx::deadTimeLikelihoodBound(*counted, 0.5 * kTs / kX), INFINITY);
}

TEST(DebounceClasses, AClassTheBoundRulesOutIsOneWhoseFitLoses) {
  // The debounce's classes (k - 0.5 spacings, k = 1..6), each fitted from a cold start as the term
  // fits them, on the log without a debounce and on the one through 1.5 spacings: wherever a class's
  // bound lies below the best earlier class's likelihood, its own fit is below it too; on the first
  // log the bound rules out every class from k = 2 on.
  const double spacing = kTs / kX;
  for (const double logTau : {0.0, 1.5}) {
    const an::Observations o = noReferenceLog(18, jitteredCounts(0.41, kX, kSd, logTau, kN));
    double best = -INFINITY;
    int ruledOut = 0;
    for (int k = 1; k <= 6; ++k) {
      const double tau = (k - 0.5) * spacing;
      auto e = engineWith(o, tau);
      const double bound = fx::deadTimeLikelihoodBound(*e, tau);
      e->restartStructure();
      const double ll = e->refitStructureQuick(4);
      EXPECT_LE(ll, bound) << "class " << k;
      if (bound + 1e-9 * (1.0 + std::fabs(best)) < best) {
        ++ruledOut;
        EXPECT_LT(ll, best) << "class " << k;
      }
      best = std::max(best, ll);
    }
    if (logTau == 0.0) {
      EXPECT_EQ(ruledOut, 5);
    }
  }
}

TEST(DebounceClasses, TheFitStartsFewerClassesColdAndEndsTheSame) {
  // The debounce with its dead time free on the log without a debounce: fitted with every class
  // started cold (the fit before the bound: six cold starts) and with the bound, which starts only
  // the first class here: the same dead time, lead, trajectory and likelihood, bit for bit.
  const an::Observations o = noReferenceLog(18, jitteredCounts(0.41, kX, kSd, 0.0, kN));
  struct Fit {
    std::vector<double> u;
    double ll;
    std::vector<fx::FittedParam> params;
    std::size_t coldStarts, ruledOut;
  };
  auto fit = [&](bool bound) {
    fx::setDebounceClassBound(bound);
    const std::size_t c0 = fx::debounceClassColdStarts();
    const std::size_t r0 = fx::debounceClassesRuledOut();
    auto e = engineWith(o, 0.0);
    e->fitAll();
    fx::setDebounceClassBound(true);
    return Fit{e->trajectory(), e->logLikelihood(), e->terms().back()->fitted(*e), fx::debounceClassColdStarts() - c0,
               fx::debounceClassesRuledOut() - r0};
  };
  const Fit every = fit(false);
  const Fit bounded = fit(true);
  EXPECT_EQ(every.coldStarts, 6U);
  EXPECT_EQ(every.ruledOut, 0U);
  EXPECT_LT(bounded.coldStarts, every.coldStarts) << bounded.coldStarts << " cold starts";
  EXPECT_EQ(bounded.coldStarts + bounded.ruledOut, every.coldStarts);
  EXPECT_EQ(bounded.u, every.u);
  EXPECT_EQ(bounded.ll, every.ll);
  ASSERT_EQ(bounded.params.size(), every.params.size());
  for (std::size_t i = 0; i < every.params.size(); ++i) {
    EXPECT_EQ(bounded.params[i].value, every.params[i].value) << every.params[i].key;
  }
}
