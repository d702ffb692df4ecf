// A candidate's fit starts from scratch as well only when the current model is a poor start
// (needsFreshStart, diagnose.cpp's planCandidate): slips that the model's own slip channel
// explains do not make it one (issue 13: on a missed-pulse log every later candidate was fitted
// twice, warm and fresh, and the fresh half never won).
#include <gtest/gtest.h>
#include <memory>
#include <string>
#include <vector>

#include "fresh_start.hpp"
#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "simulated_log.hpp"

namespace an = rwtacho::analysis;

namespace {

an::Evaluation fitted(const an::Observations& o, const std::vector<std::string>& terms) {
  an::Engine e(o);
  std::vector<std::unique_ptr<rwtacho::effects::ModelTerm>> t;
  for (const auto& name : terms) {
    t.push_back(an::makeTerm(name));
  }
  e.setTerms(std::move(t));
  e.fitAll();
  return e.evaluate(false);
}

// 150 pulses per sample, one in 500 lost: about 0.3 lost pulses per sample
const an::Observations& missedLog() {
  static const an::Observations o = an::testing::simulatedLog(30, 0.1, 3000, 2000, {"missed_pulses:p=0.002"}, true, 5);
  return o;
}

}  // namespace

TEST(FreshStart, ModelWithoutTheSlipChannelNeedsOne) {
  const an::Evaluation ev = fitted(missedLog(), {});
  long slips = 0;
  for (auto s : ev.slip) {
    slips += s < 0 ? -s : s;
  }
  EXPECT_GT(slips, 200);  // the bare model's path carries the lost pulses as slips
  EXPECT_TRUE(an::needsFreshStart(ev));
}

TEST(FreshStart, SlipsTheModelsChannelExplainsDoNotCount) {
  const an::Evaluation ev = fitted(missedLog(), {"missed_pulses"});
  double expected = 0.0;
  for (double x : ev.expectedSlip) {
    expected += x;
  }
  EXPECT_GT(expected, 200.0);  // the channel expects the lost pulses
  EXPECT_FALSE(an::needsFreshStart(ev));
}

TEST(FreshStart, CleanLogNeedsNone) {
  const an::Observations o = an::testing::simulatedLog(30, 0.1, 3000, 2000, {}, true, 5);
  EXPECT_FALSE(an::needsFreshStart(fitted(o, {})));
}

TEST(FreshStart, TheDiagnosisFitsFromScratchOnlyWhereItCanWin) {
  // a screened diagnosis on small blocks: the bare model's path is full of slips, so the first
  // step's candidates are fitted warm and from scratch (but for one whose fit starts cold anyway); the accepted
  // missed_pulses explains the slips, so the next step fits warm only; and its refit on the whole log runs the half
  // that won on the block (warm: the two tie there), not both again
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  opt.maxSteps = 2;
  opt.screenAboveSamples = 600;
  opt.screenSamples = 400;
  opt.threads = 2;
  const an::Observations o = an::testing::simulatedLog(30, 0.1, 3000, 1200, {"missed_pulses:p=0.002"}, true, 5);
  an::AnalysisResult r;
  ASSERT_EQ(an::analyze(o, opt, r), "");
  ASSERT_GE(r.steps.size(), 2U);
  ASSERT_EQ(r.steps[0].added, "missed_pulses");
  int coldOnes = 0;
  for (const an::Candidate& c : r.steps[0].candidates) {
    if (c.accepted) {
      EXPECT_FALSE(c.screened);  // refitted on the whole log
      EXPECT_EQ(c.fitsRun, 1) << c.effect;
    } else if (c.identifiable) {
      // a candidate whose own fit starts every trial cold (debounce) is fitted once: a second
      // start from scratch would repeat it
      const bool cold = an::makeTerm(c.effect)->fitStartsCold();
      coldOnes += cold ? 1 : 0;
      EXPECT_EQ(c.fitsRun, cold ? 1 : 2) << c.effect;
    }
  }
  EXPECT_GE(coldOnes, 1);
  for (const an::Candidate& c : r.steps[1].candidates) {
    if (c.identifiable) {
      EXPECT_EQ(c.fitsRun, 1) << c.effect;
    }
  }
}
