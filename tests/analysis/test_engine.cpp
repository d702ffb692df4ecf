// The analysis engine's own behaviour: the likelihood, the structure fit, gaps, determinism.
#include <cmath>
#include <gtest/gtest.h>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"
#include "simulated_log.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;
namespace sim = rwtacho::sim;
using rwtacho::analysis::testing::simulatedLog;

namespace {

std::unique_ptr<fx::ModelTerm> term(const std::string& text) {
  std::string err;
  auto spec = fx::parseEffectSpec(text, err);
  auto t = an::makeTerm(spec->name);
  EXPECT_EQ(t->setFixed(spec->params), "");
  return t;
}

}  // namespace

TEST(Engine, IdealWheelIsPredictedWithCertainty) {
  for (bool ref : {true, false}) {
    an::Engine e(simulatedLog(18, 0.1, 47.3, 2000, {}, ref));
    e.fitAll();
    const an::Evaluation ev = e.evaluate(true);
    EXPECT_LT(ev.meanNll, 1e-4) << (ref ? "with" : "without") << " ref";
    EXPECT_EQ(ev.outsideFraction, 0.0);
    EXPECT_LT(ev.noiseFloor, 1e-3);
  }
}

TEST(Engine, WrongModelScoresWorseThanTheTrueOne) {
  const an::Observations o = simulatedLog(18, 0.1, 34, 2000, {"nonuniformity:theta_e=1"}, false);
  an::Engine base(o);
  base.fitAll();
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(term("nonuniformity"));
  // the true model, fitted the way the diagnosis fits a candidate: warm from the base fit
  const std::unique_ptr<an::Engine> full = base.fork(std::move(terms));
  full->fitAll();
  EXPECT_GT(base.evaluate().meanNll, 0.1);
  EXPECT_LT(full->evaluate().meanNll, 1e-4);
}

TEST(Engine, ErrorOfTheTrueStochasticModelMatchesItsNoiseFloor) {
  // with the true loss probability fixed, the log-likelihood per sample is the model's entropy rate
  const an::Observations o = simulatedLog(18, 0.1, 47, 4000, {"missed_pulses:p=0.02"}, true, 8);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(term("missed_pulses:p=0.02"));
  an::Engine e(o);
  e.setTerms(std::move(terms));
  e.fitAll();
  const an::Evaluation ev = e.evaluate(true);
  EXPECT_NEAR(ev.meanNll, ev.noiseFloor, 0.15 * ev.noiseFloor);
}

TEST(Engine, GapsInTimeAreLostSamplesNotErrors) {
  an::Observations o = simulatedLog(18, 0.1, 47.3, 1500, {}, false);
  // drop 40 samples in the middle: the count across the gap is unknown
  o.t.erase(o.t.begin() + 700, o.t.begin() + 740);
  o.counts.erase(o.counts.begin() + 700, o.counts.begin() + 740);
  an::Engine e(o);
  e.fitAll();
  const an::Evaluation ev = e.evaluate();
  EXPECT_LT(ev.meanNll, 1e-3);
}

TEST(Engine, FittedSpeedOfAConstantWheelIsExactWithoutAReference) {
  const an::Observations o = simulatedLog(18, 0.1, 123.456, 3000, {}, false);
  an::Engine e(o);
  e.fitAll();
  const an::Evaluation ev = e.evaluate();
  // the counts bracket the angle to one pulse over 300 s: speed within 1e-3 rpm
  EXPECT_NEAR(ev.speedRpm[1500], 123.456, 1e-3);
}

TEST(Analyze, ResultDoesNotDependOnTheNumberOfThreads) {
  const an::Observations o = simulatedLog(24, 0.125, 200, 1500, {"nonuniformity:theta_e=1"}, true);
  an::AnalyzeOptions a;
  a.diagnose = true;
  a.threads = 1;
  an::AnalyzeOptions b = a;
  b.threads = 4;
  an::AnalysisResult ra;
  an::AnalysisResult rb;
  ASSERT_EQ(an::analyze(o, a, ra), "");
  ASSERT_EQ(an::analyze(o, b, rb), "");
  ASSERT_EQ(ra.steps.size(), rb.steps.size());
  ASSERT_EQ(ra.steps[0].candidates.size(), rb.steps[0].candidates.size());
  for (std::size_t i = 0; i < ra.steps[0].candidates.size(); ++i) {
    EXPECT_EQ(ra.steps[0].candidates[i].effect, rb.steps[0].candidates[i].effect);
    EXPECT_DOUBLE_EQ(ra.steps[0].candidates[i].error, rb.steps[0].candidates[i].error);
  }
}

TEST(Analyze, UserGivenEffectIsPartOfTheComparedModel) {
  const an::Observations o = simulatedLog(18, 0.1, 34, 2000, {"nonuniformity:theta_e=1"}, true);
  an::AnalyzeOptions opt;
  std::string err;
  opt.userEffects.push_back(*fx::parseEffectSpec("nonuniformity", err));
  an::AnalysisResult r;
  ASSERT_EQ(an::analyze(o, opt, r), "");
  ASSERT_EQ(r.model.size(), 1U);
  EXPECT_EQ(r.model[0], "nonuniformity");
  EXPECT_LT(r.initial.meanNll, 1e-3);
  EXPECT_FALSE(r.failure);
}

TEST(Analyze, UnknownOrInvalidUserEffectIsAnError) {
  const an::Observations o = simulatedLog(18, 0.1, 34, 200, {}, true);
  an::AnalyzeOptions opt;
  std::string err;
  opt.userEffects.push_back(*fx::parseEffectSpec("missed_pulses:p=2", err));
  an::AnalysisResult r;
  EXPECT_NE(an::analyze(o, opt, r).find("out of range"), std::string::npos);
}

// The forward pass keeps 2W+1 states about the expected slip, W = 3 + 1 + 5 standard deviations of
// the slip (not the whole slip table, which also spans the mean slip): at 150 pulses per sample
// and a loss rate of 2 % (the mean slip 3 pulses, its spread 1.7) the likelihood of every sample
// is that of the full window, but for the floor probability (1e-6) that the window's first row
// gives each of its states: one sample per segment differs by (states left out) x 1e-6 nats.
TEST(Engine, NarrowSlipWindowGivesTheFullWindowsLikelihood) {
  const an::Observations o = simulatedLog(30, 0.1, 3000, 400, {"missed_pulses:p=0.02"}, true, 4);
  an::Evaluation ev[2];
  for (int full = 0; full < 2; ++full) {
    an::EngineOptions opt;
    opt.fullSlipWindow = full == 1;
    an::Engine e(o, opt);
    std::vector<std::unique_ptr<fx::ModelTerm>> terms;
    terms.push_back(term("missed_pulses:p=0.02"));
    e.setTerms(std::move(terms));
    e.fitAll();
    ev[full] = e.evaluate(true);
  }
  ASSERT_EQ(ev[0].nll.size(), ev[1].nll.size());
  double worst = 0.0;
  std::size_t differing = 0;
  for (std::size_t n = 0; n < ev[0].nll.size(); ++n) {
    const double d = std::fabs(ev[0].nll[n] - ev[1].nll[n]);
    worst = std::max(worst, d);
    differing += d > 1e-9 ? 1U : 0U;
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_LE(differing, 2U);  // the segment's first sample (and its successor's rounding)
  EXPECT_NEAR(ev[0].meanNll, ev[1].meanNll, 1e-6);
  EXPECT_NEAR(ev[0].noiseFloor, ev[1].noiseFloor, 1e-4);
  EXPECT_GT(ev[0].meanNll, 0.1);  // a log with losses: the test is not trivially 0 = 0
}
