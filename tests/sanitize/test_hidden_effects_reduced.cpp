// The hidden-effect sweep of tests/analysis/test_hidden_effects.cpp at reduced size: every effect
// of the library hidden alone, and paired with nonuniformity, in a 300-sample log, simulated and
// diagnosed by the same code. At this size the statistics cannot promise the full test's verdicts
// (which effect is named first, the error reaching the floor), so this asserts what any log must
// give: the analysis completes without error, every error figure is finite, no step makes the
// model's error worse than where it started, and a named effect is one of the library's. Its
// purpose is the ASan + UBSan run (scripts/ci/sanitize.sh), where the full-size sweeps would take
// most of the CI budget: every fit path of the diagnosis still runs sanitized.
#include <cmath>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;
namespace sim = rwtacho::sim;

namespace {

struct Case {
  const char* name;
  int p;
  double ts;
  double rpm;
  bool ref;
  std::vector<std::string> hidden;
};

std::ostream& operator<<(std::ostream& o, const Case& c) { return o << c.name; }

class HiddenEffectReduced : public ::testing::TestWithParam<Case> {};

TEST_P(HiddenEffectReduced, TheDiagnosisCompletesWithFiniteErrorsThatDoNotGrow) {
  const Case& c = GetParam();
  sim::SimRequest req;
  req.setup.pulsesPerRev = c.p;
  req.setup.tsSec = c.ts;
  req.setup.rpm = c.rpm;
  req.setup.samples = 300;
  req.setup.seed = 11;
  req.setup.phaseDeg = 3.0;
  for (const std::string& text : c.hidden) {
    std::string err;
    auto spec = fx::parseEffectSpec(text, err);
    ASSERT_TRUE(spec.has_value()) << err;
    const fx::Effect* e = nullptr;
    ASSERT_EQ(fx::resolve(*spec, e), "");
    req.effects.push_back(sim::EffectInstance{e, spec->params});
  }
  sim::SimResult truth;
  ASSERT_EQ(sim::simulate(req, truth), "");
  an::Observations obs;
  obs.pulsesPerRev = c.p;
  obs.tsSec = c.ts;
  obs.t = truth.tNominal;
  obs.counts = truth.counts;
  if (c.ref) {
    obs.refRpm = truth.refRpm;
  }
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  an::AnalysisResult r;
  ASSERT_EQ(an::analyze(obs, opt, r), "");
  EXPECT_FALSE(r.verdict.empty());
  ASSERT_TRUE(std::isfinite(r.initial.meanNll)) << r.verdict;
  ASSERT_TRUE(std::isfinite(r.final.meanNll)) << r.verdict;
  EXPECT_LE(r.final.meanNll, r.initial.meanNll + 1e-9) << r.verdict;
  for (const auto& s : r.steps) {
    for (const auto& cand : s.candidates) {
      EXPECT_NE(fx::findEffect(cand.effect), nullptr) << "candidate '" << cand.effect << "'";
    }
  }
  if (!r.missingEffect.empty()) {
    EXPECT_NE(fx::findEffect(r.missingEffect), nullptr) << "named '" << r.missingEffect << "'";
  }
}

// One case per effect of the full sweep's "Alone" list (its specification, speed and P), a
// control, and the full sweep's "WithNonuniformity" pairs.
INSTANTIATE_TEST_SUITE_P(Alone, HiddenEffectReduced,
                         ::testing::Values(Case{"nonuniformity", 18, 0.1, 47, true, {"nonuniformity:theta_e=1"}},
                                           Case{"acceleration", 18, 0.1, 47, false, {"acceleration:rate=0.5"}},
                                           Case{"speed_ripple", 18, 0.1, 47, false, {"speed_ripple:k=2,fraction=0.02"}},
                                           Case{
                                               "sampling_jitter", 30, 0.125, 47, true, {"sampling_jitter:sigma=0.002"}},
                                           Case{"clock_drift", 18, 0.1, 311, true, {"clock_drift:ppm=200"}},
                                           Case{"missed_pulses", 30, 0.125, 47, true, {"missed_pulses:p=0.01"}},
                                           Case{"spurious_pulses", 18, 0.1, 47, true, {"spurious_pulses:rate=0.2"}},
                                           Case{"edge_jitter", 24, 0.125, 613, true, {"edge_jitter:sigma=0.002"}},
                                           Case{"debounce", 18, 0.1, 311, true, {"debounce:min_spacing=0.0139"}},
                                           Case{"counter_width", 18, 0.1, 311, true, {"counter_width:bits=3"}},
                                           Case{"control", 24, 0.125, 613, false, {}}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

INSTANTIATE_TEST_SUITE_P(
    WithNonuniformity, HiddenEffectReduced,
    ::testing::Values(
        Case{"acceleration", 18, 0.1, 47, false, {"nonuniformity:theta_e=1", "acceleration:rate=0.4"}},
        Case{"sampling_jitter", 24, 0.125, 211, true, {"nonuniformity:theta_e=1", "sampling_jitter:sigma=0.0006"}},
        Case{"clock_drift", 18, 0.1, 311, true, {"nonuniformity:theta_e=1", "clock_drift:ppm=150"}},
        Case{"missed_pulses", 30, 0.125, 47, true, {"nonuniformity:theta_e=0.8", "missed_pulses:p=0.01"}},
        Case{"spurious_pulses", 18, 0.1, 47, false, {"nonuniformity:theta_e=1", "spurious_pulses:rate=0.2"}},
        Case{"debounce", 18, 0.1, 311, true, {"nonuniformity:theta_e=1", "debounce:min_spacing=0.0139"}},
        Case{"counter_width", 18, 0.1, 311, true, {"nonuniformity:theta_e=1", "counter_width:bits=3"}}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
