// The initial fits (src/analysis/initial_fits.cpp): the counts as a first path, the spectral
// candidate speeds of the progressive start, and the reference start's phase scan.
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "engine_fixture.hpp"
#include "rank_prefix_bound.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/params.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

/// Counts of an ideal wheel (no offsets) at x pulses per sample from phase u0.
std::vector<std::int64_t> idealCounts(double u0, double x, std::size_t n) {
  std::vector<std::int64_t> c;
  for (std::size_t i = 1; i <= n; ++i) {
    c.push_back(static_cast<std::int64_t>(std::floor(u0 + x * static_cast<double>(i)) -
                                          std::floor(u0 + x * static_cast<double>(i - 1))));
  }
  return c;
}

/// A log of these counts without a reference: P pulses a revolution, one sample every 0.1 s.
an::Observations noReferenceLog(int pulsesPerRev, std::vector<std::int64_t> counts) {
  an::Observations o;
  o.pulsesPerRev = pulsesPerRev;
  o.tsSec = 0.1;
  o.counts = std::move(counts);
  for (std::size_t n = 1; n <= o.counts.size(); ++n) {
    o.t.push_back(0.1 * static_cast<double>(n));
  }
  return o;
}

// The counts of a wheel at x pulses a sample from phase u0 whose pulses each pass off their place by
// a normal of sd spacings (seed 5): pulse j passes at j + sd z, counted in the sample whose interval
// holds it
std::vector<std::int64_t> jitteredCounts(double u0, double x, double sd, std::size_t n) {
  std::mt19937 rng(5);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<std::int64_t> counts(n, 0);
  for (auto j = static_cast<std::int64_t>(u0) - 10; j < static_cast<std::int64_t>(u0 + x * n) + 10; ++j) {
    const double at = static_cast<double>(j) + sd * z(rng);  // where pulse j passes, in pulses
    const double s = std::ceil((at - u0) / x);               // the sample whose interval holds it
    if (s >= 1.0 && s <= static_cast<double>(n)) {
      ++counts[static_cast<std::size_t>(s) - 1];
    }
  }
  return counts;
}

}  // namespace

TEST(InitialFits, PathIsTheCumulativeCountAcrossAGapAtTheMeanRate) {
  // two segments: samples 0..2, then (after a gap of 1 s) samples 3..4
  an::Engine::Impl m = an::test::makeImpl(18, 0.1, 5, {3, 4, 5, 4, 4});
  m.nBoundaries = 7;
  m.tB = {0.0, 0.1, 0.2, 0.3, 1.2, 1.3, 1.4};
  m.isReset = {1, 0, 0, 0, 1, 0, 0};
  m.sampleEnd = {1, 2, 3, 5, 6};
  an::initialPath(m);
  // 20 pulses in 5 samples of 0.1 s: 40 per second, so 36 pulses in the 0.9 s gap
  EXPECT_EQ(m.path, (std::vector<std::int64_t>{0, 3, 7, 12, 48, 52, 56}));
}

TEST(InitialFits, SpectralCandidatesContainTheTrueSpeed) {
  for (double x : {3.3, 12.871, 0.43}) {
    const auto c = idealCounts(0.21, x, 1024);
    const auto cands = an::spectralCandidates(c, c.size());
    double nearest = 1e9;
    for (double v : cands) {
      nearest = std::min(nearest, std::fabs(v - x));
    }
    EXPECT_LT(nearest, 2e-3) << "x " << x << ", " << cands.size() << " candidates";
  }
  // too short for a spectrum: the mean count only
  const auto c = idealCounts(0.21, 3.3, 40);
  const auto cands = an::spectralCandidates(c, c.size());
  ASSERT_EQ(cands.size(), 1U);
  EXPECT_NEAR(cands[0], 3.3, 0.1);
}

TEST(InitialFits, GridSlotsCountTheLostSamplesOfAGap) {
  // a jittered step is one slot (below 1.5 Ts); 0.19 s is a gap of one lost sample
  EXPECT_EQ(an::gridSlots({0.1, 0.2, 0.31, 0.5, 0.6, 1.0}, 0.1), (std::vector<std::size_t>{0, 1, 2, 4, 5, 9}));
}

TEST(InitialFits, SpectralCandidatesContainTheTrueSpeedAcrossManyGaps) {
  // 611 rpm, P = 18, Ts = 0.02 s (3.666 pulses per sample), one to three samples lost every 8 to
  // 50 samples: the samples before the first gap are too few for a spectrum, the grid is not
  const double x = 611.0 * 18.0 / 60.0 * 0.02;
  const auto all = idealCounts(0.21, x, 1800);
  std::vector<std::int64_t> c;
  std::vector<double> t;
  std::mt19937_64 rng(4);
  std::size_t nextGap = 9;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i == nextGap) {
      i += rng() % 3;  // this sample and up to two more are lost
      nextGap = i + 8 + rng() % 43;
      continue;
    }
    c.push_back(all[i]);
    t.push_back(0.02 * static_cast<double>(i + 1));
  }
  ASSERT_LT(c.size(), all.size() - 30);
  const auto cands = an::spectralCandidates(c, an::gridSlots(t, 0.02), c.size());
  double nearest = 1e9;
  for (double v : cands) {
    nearest = std::min(nearest, std::fabs(v - x));
  }
  EXPECT_LT(nearest, 2e-3) << cands.size() << " candidates";
  // without gaps the grid is the sample index: the same candidates as before
  std::vector<std::size_t> slot(all.size());
  for (std::size_t i = 0; i < slot.size(); ++i) {
    slot[i] = i;
  }
  EXPECT_EQ(an::spectralCandidates(all, slot, all.size()), an::spectralCandidates(all, all.size()));
}

TEST(InitialFits, ReferenceStartFindsThePhaseOfAnIdealWheel) {
  // 47 rpm, P = 18, 0.1 s: 1.41 pulses per sample; the reference gives the speed, the scan the phase
  an::Observations o;
  o.pulsesPerRev = 18;
  o.tsSec = 0.1;
  const double x = 47.0 * 18.0 / 60.0 * 0.1;
  o.counts = idealCounts(0.63, x, 200);
  for (std::size_t n = 1; n <= o.counts.size(); ++n) {
    o.t.push_back(0.1 * static_cast<double>(n));
    o.refRpm.push_back(47.0);
  }
  an::Engine e(o);
  e.fitAll();
  EXPECT_GT(e.logLikelihood(), -1e-5 * 200);  // only the floors (a wrong phase: several nats per sample)
  const std::vector<double>& u = e.trajectory();
  for (std::size_t n = 0; n < o.counts.size(); ++n) {
    EXPECT_EQ(static_cast<std::int64_t>(std::floor(u[n + 1]) - std::floor(u[n])), o.counts[n]) << n;
  }
}

TEST(InitialFits, TheRankingOfSpectralSpeedsStopsHopelessScoresAndKeepsTheSameStart) {
  // 61.37 pulses a sample (P = 36, 1023 rpm), no reference, two pulses missed: the progressive
  // start ranks thousands of spectral speeds on the first 64 samples and keeps the 48 best. A
  // score that cannot end above the 48th best so far stops early; the fit is the one of the
  // ranking that runs every score in full, bit for bit (on the old ranking no score stopped)
  std::vector<std::int64_t> counts = idealCounts(0.37, 61.37, 600);
  counts[100] -= 1;
  counts[317] -= 1;
  const an::Observations o = noReferenceLog(36, counts);
  struct Fit {
    std::vector<double> u;
    double ll;
    std::size_t scores, stopped;
  };
  auto fit = [&](bool earlyStop) {
    an::setProgressiveRankEarlyStop(earlyStop);
    const std::size_t s0 = an::progressiveRankScores();
    const std::size_t t0 = an::progressiveRankScoresStopped();
    an::Engine e(o);
    e.fitAll();
    an::setProgressiveRankEarlyStop(true);
    return Fit{e.trajectory(), e.logLikelihood(), an::progressiveRankScores() - s0,
               an::progressiveRankScoresStopped() - t0};
  };
  const Fit full = fit(false);
  const Fit early = fit(true);
  ASSERT_GT(full.scores, 4U * 48U);  // the ranking ran (more candidates than it keeps)
  EXPECT_EQ(full.stopped, 0U);
  EXPECT_EQ(early.scores, full.scores);
  EXPECT_GT(early.stopped, early.scores / 2) << early.stopped << " of " << early.scores << " stopped";
  EXPECT_EQ(early.u, full.u);
  EXPECT_EQ(early.ll, full.ll);
  EXPECT_GT(full.ll, -1.0 * 600);  // the speed was found (a wrong one: several nats per sample)
}

TEST(InitialFits, TheRankingLeavesASharpModelsScoresToTheMemo) {
  // The same speed without jitter (P = 18, 45.37 pulses a sample, no reference) and the base model:
  // the emission is sharp, so the ranking's scores are served by the memo of trajectories read the
  // same, and the forward pass's own early stop cuts the rest. A bound from the first samples would
  // run a pass the memo does not see before each lookup (issue 13: the sharp candidates' block fits
  // took twice as long with it), so here every score goes to the memo and the pass.
  const std::size_t n = 600;
  const an::Observations o = noReferenceLog(18, idealCounts(0.41, 45.37, n));
  const std::size_t s0 = an::progressiveRankScores();
  const std::size_t f0 = an::progressiveRankFullScores();
  an::Engine e(o);
  e.fitAll();
  const std::size_t scores = an::progressiveRankScores() - s0;
  ASSERT_GT(scores, 4U * 48U);  // the ranking ran (more candidates than it keeps)
  EXPECT_EQ(an::progressiveRankFullScores() - f0, scores) << "scores ruled out before the memo was asked";
  EXPECT_GT(e.logLikelihood(), -0.1 * static_cast<double>(n));  // the speed was found
}

TEST(InitialFits, TheRankingRulesOutHopelessLinesFromTheirFirstSamplesAndKeepsTheSameStart) {
  // An edge-jitter log without a reference at 45.37 pulses a sample (P = 18, 1512 rpm), each
  // pulse's time off by a normal of 0.3 spacings, the jitter in the model at that size: the
  // ranking of the spectral speeds scores each line under the jitter's emission. A line is first
  // run on its first samples; one whose bound from them (their likelihood plus the most each later
  // sample can add) is below the 48th best so far is ruled out without the pass on the whole
  // short block. The fit is the one of the ranking that runs every score in full, bit for bit, and
  // far fewer scores run on the whole block (before this bound every score did).
  const double x = 45.37;
  const double sd = 0.3;  // spacings
  const std::size_t n = 600;
  const an::Observations o = noReferenceLog(18, jitteredCounts(0.41, x, sd, n));
  struct Fit {
    std::vector<double> u;
    double ll;
    std::size_t scores, full;
  };
  auto fit = [&](bool earlyStop) {
    an::setProgressiveRankEarlyStop(earlyStop);
    const std::size_t s0 = an::progressiveRankScores();
    const std::size_t f0 = an::progressiveRankFullScores();
    an::Engine e(o);
    std::vector<std::unique_ptr<fx::ModelTerm>> terms;
    terms.push_back(an::makeTerm("edge_jitter"));
    fx::Params sigma;
    sigma.set("sigma", std::to_string(sd / (x / 0.1)));
    EXPECT_EQ(terms.back()->setFixed(sigma), "");
    e.setTerms(std::move(terms));
    e.fitAll();
    an::setProgressiveRankEarlyStop(true);
    return Fit{e.trajectory(), e.logLikelihood(), an::progressiveRankScores() - s0,
               an::progressiveRankFullScores() - f0};
  };
  const Fit full = fit(false);
  const Fit early = fit(true);
  ASSERT_GT(full.scores, 4U * 48U);  // the ranking ran (more candidates than it keeps)
  EXPECT_EQ(full.full, full.scores);
  EXPECT_EQ(early.scores, full.scores);
  EXPECT_LT(early.full, early.scores / 4) << early.full << " of " << early.scores << " on the whole block";
  EXPECT_EQ(early.u, full.u);
  EXPECT_EQ(early.ll, full.ll);
  EXPECT_GT(full.ll, -2.0 * static_cast<double>(n));  // the speed was found
}

TEST(InitialFits, TheRankingsLinesKeepTheSlotsAndSlipTablesTheFirstLaidAndKeepTheSameStart) {
  // The edge-jitter log of the test above (600 samples, no reference, 45.37 pulses a sample), fitted
  // with the edge jitter alone and with a debounce that keeps every pulse (0.3 spacings, a sharp,
  // filtered emission: the ranking's scores then go to the memo). The ranking's lines and each scan's
  // change only the trajectory, so after its first line a run keeps the slots and slip tables that
  // line laid: the fit is the one of the run that lays them for every line, bit for bit, and far
  // fewer lines lay them (before this every line did: at least one preparation per score).
  const double x = 45.37;
  const double sd = 0.3;
  const std::size_t n = 600;
  const an::Observations o = noReferenceLog(18, jitteredCounts(0.41, x, sd, n));
  struct Fit {
    std::vector<double> u;
    double ll;
    std::size_t scores, preparations;
  };
  for (const bool debounce : {false, true}) {
    auto fit = [&](bool keep) {
      an::setScoreRunsKeepTables(keep);
      const std::size_t s0 = an::progressiveRankScores();
      const std::size_t p0 = an::lineTablePreparations();
      an::Engine e(o);
      std::vector<std::unique_ptr<fx::ModelTerm>> terms;
      terms.push_back(an::makeTerm("edge_jitter"));
      EXPECT_EQ(terms.back()->setFixed(
                    fx::Params(std::map<std::string, std::string>{{"sigma", std::to_string(sd / (x / 0.1))}})),
                "");
      if (debounce) {
        terms.push_back(an::makeTerm("debounce"));
        EXPECT_EQ(terms.back()->setFixed(
                      fx::Params(std::map<std::string, std::string>{{"min_spacing", std::to_string(0.3 * 0.1 / x)}})),
                  "");
      }
      e.setTerms(std::move(terms));
      e.fitAll();
      an::setScoreRunsKeepTables(true);
      return Fit{e.trajectory(), e.logLikelihood(), an::progressiveRankScores() - s0, an::lineTablePreparations() - p0};
    };
    const Fit every = fit(false);
    const Fit kept = fit(true);
    ASSERT_GT(every.scores, 4U * 48U) << "debounce " << debounce;  // the ranking ran
    EXPECT_GE(every.preparations, every.scores) << "debounce " << debounce;
    EXPECT_EQ(kept.scores, every.scores) << "debounce " << debounce;
    EXPECT_LT(kept.preparations, kept.scores / 10)
        << "debounce " << debounce << ": " << kept.preparations << " preparations for " << kept.scores << " scores";
    EXPECT_EQ(kept.u, every.u) << "debounce " << debounce;
    EXPECT_EQ(kept.ll, every.ll) << "debounce " << debounce;
  }
}
