// A candidate's fit beside the current model (candidate_fits.hpp) and its own gain (own_gain.hpp):
// the figures against the model, the halves on the threads, the gain that is the refit's. Logs
// written here (a wheel at constant speed with some pulses lost), 1 500 samples: about a second.
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "candidate_fits.hpp"
#include "own_gain.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

/// P 18 evenly spaced pulses at 300 rpm (9 a sample), every `lostEvery`-th pulse lost (none when
/// 0); with ref_rpm (the true speed) or without.
an::Observations lossLog(std::size_t n, int lostEvery, bool ref) {
  an::Observations o;
  o.pulsesPerRev = 18;
  o.tsSec = 0.1;
  std::int64_t pulse = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    std::int64_t c = 0;
    for (int k = 0; k < 9; ++k) {
      ++pulse;
      c += lostEvery > 0 && pulse % lostEvery == 0 ? 0 : 1;
    }
    o.t.push_back(0.1 * static_cast<double>(i));
    o.counts.push_back(c);
    if (ref) {
      o.refRpm.push_back(300.0);
    }
  }
  return o;
}

struct Current {
  std::unique_ptr<an::Engine> engine;
  an::Evaluation ev;
};

Current paperModel(const an::Observations& obs) {
  Current c;
  c.engine = std::make_unique<an::Engine>(obs);
  c.engine->fitAll();
  c.ev = c.engine->evaluate(true);
  return c;
}

}  // namespace

TEST(CandidateFit, AnEffectTheLogCannotShowIsNotFittedAndLosesItsPenalty) {
  // a clock error needs ref_rpm: without it, it is the same as a slightly different speed
  const an::Observations obs = lossLog(1500, 0, false);
  const Current cur = paperModel(obs);
  an::CandidateFit f = an::planCandidate(*cur.engine, cur.ev, fx::findEffect("clock_drift"), false);
  EXPECT_FALSE(f.identifiable);
  EXPECT_FALSE(f.needFresh);
  const an::Tried t = an::finishCandidate(f);
  EXPECT_FALSE(t.c.identifiable);
  EXPECT_EQ(t.engine, nullptr);
  EXPECT_EQ(t.c.fitsRun, 0);
  EXPECT_DOUBLE_EQ(t.c.deltaBic, -std::log(1500.0));
  EXPECT_NE(t.c.evidence.find("not identifiable"), std::string::npos) << t.c.evidence;
}

TEST(CandidateFit, ACandidateThatExplainsTheFailureGainsByBic) {
  // one pulse in 50 lost: missed_pulses explains it, its figures are against the paper model
  const an::Observations obs = lossLog(1500, 50, true);
  const Current cur = paperModel(obs);
  std::vector<an::CandidateFit> fits;
  fits.push_back(an::planCandidate(*cur.engine, cur.ev, fx::findEffect("missed_pulses"), true));
  fits.push_back(an::planCandidate(*cur.engine, cur.ev, fx::findEffect("clock_drift"), true));
  std::map<std::string, an::HalfCost> costs;
  std::vector<int> done(fits.size(), 0);
  an::runCandidateFits(fits, 2, costs, [&](std::size_t i, double sec) {
    ++done[i];
    EXPECT_GE(sec, 0.0);
  });
  EXPECT_EQ(done, (std::vector<int>{1, 1}));  // each fit reported once, when its halves are done
  ASSERT_EQ(costs.count("missed_pulses"), 1U);
  EXPECT_GE(costs["missed_pulses"].warm, 0.0);  // its warm half's time, per sample
  const an::Tried mp = an::finishCandidate(fits[0]);
  ASSERT_NE(mp.engine, nullptr);
  EXPECT_TRUE(mp.c.identifiable);
  EXPECT_EQ(mp.c.effect, "missed_pulses");
  EXPECT_GE(mp.c.fitsRun, 1);
  EXPECT_GE(mp.c.extraDof, 1);
  EXPECT_LT(mp.c.error, cur.ev.meanNll);
  EXPECT_GT(mp.c.deltaBic, 10.0);
  // delta BIC is the BIC of the model less the model with the candidate
  const double n = 1500.0;
  const double expect = (2.0 * n * cur.ev.meanNll + cur.engine->degreesOfFreedom() * std::log(n)) -
                        (2.0 * n * mp.eval.meanNll + mp.engine->degreesOfFreedom() * std::log(n));
  EXPECT_NEAR(mp.c.deltaBic, expect, 1e-9 * std::fabs(expect));
  EXPECT_GE(mp.eval.noiseFloor, 0.0);  // evaluated with the noise floor, as planned
}

TEST(CandidateFit, TheThreadsDoNotChangeAnyResult) {
  const an::Observations obs = lossLog(1500, 50, true);
  const Current cur = paperModel(obs);
  std::vector<std::vector<double>> figures;
  for (unsigned threads : {1U, 2U}) {
    std::vector<an::CandidateFit> fits;
    for (const char* name : {"missed_pulses", "spurious_pulses", "edge_jitter"}) {
      fits.push_back(an::planCandidate(*cur.engine, cur.ev, fx::findEffect(name), false));
    }
    std::map<std::string, an::HalfCost> costs;
    an::runCandidateFits(fits, threads, costs, [](std::size_t, double) {});
    std::vector<double> f;
    for (auto& fit : fits) {
      const an::Tried t = an::finishCandidate(fit);
      f.push_back(t.c.deltaBic);
      f.push_back(t.c.error);
    }
    figures.push_back(f);
  }
  EXPECT_EQ(figures[0], figures[1]);
}

TEST(OwnGain, AGainThatIsTheRefitsIsNotTheCandidates) {
  // the figures by hand: a candidate of one more parameter, its error against the refitted model's
  const an::Observations obs = lossLog(1500, 0, true);
  an::Engine current(obs);
  an::Engine refitted(obs);
  an::Tried t;
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(fx::findEffect("spurious_pulses")->makeTerm());
  t.engine = std::make_unique<an::Engine>(obs);
  t.engine->setTerms(std::move(terms));
  const int extra = t.engine->degreesOfFreedom() - refitted.degreesOfFreedom();
  ASSERT_GE(extra, 1);
  const double n = 1500.0;
  an::Evaluation currentEval;
  an::Evaluation refittedEval;
  currentEval.meanNll = 0.20;
  refittedEval.meanNll = 0.10;  // the refit alone gains 2 n 0.1 = 300
  t.c.effect = "spurious_pulses";
  t.c.deltaBic = 280.0;
  // the candidate's error 0.001 nats per sample below the refit's: 2 n 0.001 - extra ln n
  t.eval.meanNll = 0.099;
  const double own = 2.0 * n * 0.001 - extra * std::log(n);
  EXPECT_TRUE(an::ownGainTooSmall(current, currentEval, refitted, refittedEval, t, 10.0));
  EXPECT_NEAR(t.c.ownDeltaBic, own, 1e-9);
  EXPECT_TRUE(t.c.notOwnGain);
  EXPECT_NE(t.c.evidence.find("its own gain is too small"), std::string::npos) << t.c.evidence;
  // 0.01 nats per sample below it: its own gain, 30 - extra ln n, is above 10
  an::Tried own2;
  own2.engine = t.engine->fork(t.engine->cloneTerms());
  own2.c.effect = "spurious_pulses";
  own2.eval.meanNll = 0.09;
  EXPECT_FALSE(an::ownGainTooSmall(current, currentEval, refitted, refittedEval, own2, 10.0));
  EXPECT_NEAR(own2.c.ownDeltaBic, 2.0 * n * 0.01 - extra * std::log(n), 1e-9);
  EXPECT_FALSE(own2.c.notOwnGain);
  EXPECT_TRUE(own2.c.evidence.empty());
}

TEST(OwnGain, TheBaselineIsNoWorseThanTheModelItRefits) {
  const an::Observations obs = lossLog(1500, 50, true);
  an::Engine current(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(fx::findEffect("missed_pulses")->makeTerm());
  current.setTerms(std::move(terms));
  current.fitAll();
  const an::Evaluation ev = current.evaluate(true);
  const an::Baseline b = an::fitBaseline(current);
  ASSERT_NE(b.engine, nullptr);
  EXPECT_LE(b.eval.meanNll, ev.meanNll + 1e-9);
  EXPECT_GE(b.eval.noiseFloor, 0.0);
  EXPECT_EQ(b.engine->degreesOfFreedom(), current.degreesOfFreedom());
}
