// The whole-log refits of a long log's screened candidates (whole_log_refits.hpp, diagnose.cpp):
// which are refitted, which run at the same time, and that running them at the same time changes
// no result. Issue 13: on the 1 000 000-sample sampling-jitter log both jitters are refitted on the
// whole log, one after the other on one thread (153 s and 56 s of the run's 232 s wall).
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "test_data_log.hpp"
#include "whole_log_refits.hpp"

namespace an = rwtacho::analysis;

TEST(WholeLogRefits, ARunnerUpWithinReachOfTheBestsScreenedFigureIsRefittedBesideIt) {
  // whatever the best's refit gives, min(screened, refitted) <= 1000, so 1000 - 900 <= 200 holds
  const an::WholeLogRefits plan = an::planWholeLogRefits({1000.0, 900.0, 800.0}, 200.0);
  EXPECT_EQ(plan.together, (std::vector<std::size_t>{0, 1}));
  EXPECT_FALSE(plan.runnerUpAfter);
  // at the edge of the margin (the old loop's test is "more than the margin": no break)
  EXPECT_EQ(an::planWholeLogRefits({1000.0, 800.0}, 200.0).together.size(), 2U);
}

TEST(WholeLogRefits, AFarRunnerUpWaitsForTheBestsRefittedFigure) {
  const an::WholeLogRefits plan = an::planWholeLogRefits({1000.0, 700.0}, 200.0);
  EXPECT_EQ(plan.together, (std::vector<std::size_t>{0}));
  EXPECT_TRUE(plan.runnerUpAfter);
  // the best's whole-log fit gained less than its block promised: the runner-up is in reach again
  EXPECT_TRUE(an::runnerUpInReach(1000.0, 850.0, 700.0, 200.0));
  EXPECT_FALSE(an::runnerUpInReach(1000.0, 1200.0, 700.0, 200.0));
  EXPECT_FALSE(an::runnerUpInReach(1000.0, 850.0, -5.0, 200.0));  // a runner-up that loses is never refitted
}

TEST(WholeLogRefits, NothingThatLosesIsRefitted) {
  EXPECT_TRUE(an::planWholeLogRefits({}, 200.0).together.empty());
  EXPECT_TRUE(an::planWholeLogRefits({-3.0, -4.0}, 200.0).together.empty());
  const an::WholeLogRefits one = an::planWholeLogRefits({50.0, 0.0}, 200.0);
  EXPECT_EQ(one.together, (std::vector<std::size_t>{0}));
  EXPECT_FALSE(one.runnerUpAfter);
  EXPECT_EQ(an::planWholeLogRefits({50.0}, 200.0).together.size(), 1U);
}

namespace {

an::Observations jitterLog() {
  // a third of it: seconds, also under ThreadSanitizer
  return an::testing::readDataLog("jitter_P18_1500rpm_3000.csv").slice(0, 1000);
}

struct Diagnosis {
  an::AnalysisResult r;
  std::vector<std::string> refitPhases;
};

Diagnosis diagnoseScreened(const an::Observations& o, unsigned threads) {
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  opt.maxSteps = 1;
  opt.screenAboveSamples = 800;
  opt.screenSamples = 300;
  opt.threads = threads;
  Diagnosis run;
  opt.progress = [&run](const an::Progress& p) {
    if (p.phase.find("on the whole log") != std::string::npos &&
        (run.refitPhases.empty() || run.refitPhases.back() != p.phase)) {
      run.refitPhases.push_back(p.phase);
    }
  };
  EXPECT_EQ(an::analyze(o, opt, run.r), "");
  return run;
}

}  // namespace

// Named Analyze.* so that it also runs under ThreadSanitizer (the host-tsan preset's filter).
TEST(Analyze, TheTwoJittersAreRefittedOnTheWholeLogTogether) {
  // the sampling-jitter log (P 18, 1500 rpm), 1 000 samples screened on 300 of them: both
  // jitters fit the block alike, so both are refitted on the whole log, in one phase, on two threads
  const Diagnosis two = diagnoseScreened(jitterLog(), 2);
  ASSERT_EQ(two.refitPhases.size(), 1U);
  EXPECT_NE(two.refitPhases[0].find("edge_jitter"), std::string::npos) << two.refitPhases[0];
  EXPECT_NE(two.refitPhases[0].find("sampling_jitter"), std::string::npos) << two.refitPhases[0];
  ASSERT_FALSE(two.r.steps.empty());
  int refitted = 0;
  for (const an::Candidate& c : two.r.steps[0].candidates) {
    refitted += c.screened ? 0 : 1;
  }
  EXPECT_EQ(refitted, 2) << "both jitters refitted on the whole log";
}

TEST(WholeLogRefits, TheRefitsTogetherGiveTheSameResultsAsOnOneThread) {
  const an::Observations o = jitterLog();
  const Diagnosis two = diagnoseScreened(o, 2);
  const Diagnosis one = diagnoseScreened(o, 1);
  EXPECT_EQ(one.refitPhases, two.refitPhases);
  // the same results, bit for bit, in the same order
  ASSERT_EQ(one.r.steps.size(), two.r.steps.size());
  ASSERT_FALSE(two.r.steps.empty());
  for (std::size_t s = 0; s < one.r.steps.size(); ++s) {
    const auto& a = one.r.steps[s].candidates;
    const auto& b = two.r.steps[s].candidates;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].effect, b[i].effect);
      EXPECT_EQ(a[i].deltaBic, b[i].deltaBic) << a[i].effect;
      EXPECT_EQ(a[i].error, b[i].error) << a[i].effect;
      EXPECT_EQ(a[i].screened, b[i].screened) << a[i].effect;
      EXPECT_EQ(a[i].evidence, b[i].evidence) << a[i].effect;
      ASSERT_EQ(a[i].params.size(), b[i].params.size()) << a[i].effect;
      for (std::size_t k = 0; k < a[i].params.size(); ++k) {
        EXPECT_EQ(a[i].params[k].value, b[i].params[k].value) << a[i].effect << " " << a[i].params[k].key;
      }
    }
    EXPECT_EQ(one.r.steps[s].added, two.r.steps[s].added);
  }
  EXPECT_EQ(one.r.verdict, two.r.verdict);
  EXPECT_EQ(one.r.final.meanNll, two.r.final.meanNll);
}
