// Count logs with gaps (lost samples, issue 9): a bus or a telemetry link that loses one sample in
// thirty must not cost the analysis the wheel's speed or its pulse pattern. Logs from the
// simulator with tens of samples removed at random; the analysis must fit them as well as the
// whole log and name the hidden effect.
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/model_term.hpp"
#include "simulated_log.hpp"

namespace an = rwtacho::analysis;
using rwtacho::analysis::testing::simulatedLog;

namespace {

/// The log with `gaps` runs of one to three samples removed at random (none in the first 5).
an::Observations withGaps(const an::Observations& o, int gaps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<char> lost(o.size(), 0);
  for (int k = 0; k < gaps; ++k) {
    const std::size_t at = 5 + rng() % (o.size() - 10);
    const std::size_t len = 1 + rng() % 3;
    for (std::size_t i = at; i < at + len && i < o.size(); ++i) {
      lost[i] = 1;
    }
  }
  an::Observations g;
  g.pulsesPerRev = o.pulsesPerRev;
  g.tsSec = o.tsSec;
  for (std::size_t i = 0; i < o.size(); ++i) {
    if (lost[i] == 0) {
      g.t.push_back(o.t[i]);
      g.counts.push_back(o.counts[i]);
      if (o.hasRef()) {
        g.refRpm.push_back(o.refRpm[i]);
      }
    }
  }
  return g;
}

std::size_t gapCount(const an::Observations& o) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < o.size(); ++i) {
    n += o.t[i] - o.t[i - 1] > 1.5 * o.tsSec ? 1U : 0U;
  }
  return n;
}

}  // namespace

TEST(Gaps, AnIdealWheelIsPredictedWithCertaintyAcrossFiftyGaps) {
  // 611 rpm, P = 18, Ts = 0.02 s: 3.67 pulses per sample, a gap every 35 samples or so
  const an::Observations o = withGaps(simulatedLog(18, 0.02, 611, 1800, {}, false, 3), 50, 1);
  ASSERT_GE(gapCount(o), 40U);
  an::Engine e(o);
  e.fitAll();
  EXPECT_LT(e.evaluate().meanNll, 1e-3);
}

TEST(Gaps, AShortLogWithGapsFitsItsPulseOffsetsToTheFloor) {
  // 480 samples, 20 gaps: too short for the progressive start of a log without gaps, and the raw
  // cumulative count guesses each gap's count; the fit with the true model must still reach the floor
  const an::Observations o = withGaps(simulatedLog(18, 0.02, 611, 480, {"nonuniformity:theta_e=1"}, false, 3), 20, 1);
  ASSERT_GE(gapCount(o), 15U);
  std::vector<std::unique_ptr<rwtacho::effects::ModelTerm>> terms;
  terms.push_back(an::makeTerm("nonuniformity"));
  an::Engine e(o);
  e.setTerms(std::move(terms));
  e.fitAll();
  EXPECT_LT(e.evaluate().meanNll, 1e-3);
}

TEST(Gaps, NonuniformityIsNamedFirstAndTheErrorFallsToTheFloorAcrossFiftyGaps) {
  // the flight nodes' telemetry of issue 9's bus test: theta_e = 1 deg, two speeds
  for (double rpm : {437.0, 611.0}) {
    const an::Observations o =
        withGaps(simulatedLog(18, 0.02, rpm, 1800, {"nonuniformity:theta_e=1"}, false, 3), 50, 1);
    ASSERT_GE(gapCount(o), 40U);
    an::AnalyzeOptions opt;
    opt.diagnose = true;
    an::AnalysisResult r;
    ASSERT_EQ(an::analyze(o, opt, r), "");
    std::printf("GAPS %g rpm: %s\n", rpm, r.verdict.c_str());
    EXPECT_EQ(r.missingEffect, "nonuniformity") << rpm << " rpm: " << r.verdict;
    EXPECT_LT(r.initial.meanNll, 1.0) << rpm << " rpm: the model without the effect fitted badly";
    EXPECT_LT(r.final.meanNll, 1e-3) << rpm << " rpm: " << r.verdict;
  }
}
