// The analysis loop on data with a hidden effect (issue 4): for each effect of the library, alone
// and paired with nonuniformity, a log is simulated with the effect hidden from the analysis
// (several speeds, P in 18..30, Ts 0.1 and 0.125, with and without ref_rpm), and the diagnosis
// must name it first, fit its parameters within the stated tolerance, and bring the error down
// to the model's noise floor. Effects the counts cannot show in a given log (a clock error
// without a reference, ...) must leave the analysis saying nothing is missing, and so must a
// control log without any effect.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <set>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;
namespace sim = rwtacho::sim;

namespace {

struct Log {
  an::Observations obs;
  sim::SimResult truth;
};

Log simulate(int p, double ts, double rpm, bool withRef, const std::vector<std::string>& effects, std::size_t samples,
             std::uint64_t seed) {
  sim::SimRequest req;
  req.setup.pulsesPerRev = p;
  req.setup.tsSec = ts;
  req.setup.rpm = rpm;
  req.setup.samples = samples;
  req.setup.seed = seed;
  req.setup.phaseDeg = 3.0;
  for (const std::string& text : effects) {
    std::string err;
    auto spec = fx::parseEffectSpec(text, err);
    EXPECT_TRUE(spec.has_value()) << err;
    const fx::Effect* e = nullptr;
    err = fx::resolve(*spec, e);
    EXPECT_EQ(err, "");
    req.effects.push_back(sim::EffectInstance{e, spec->params});
  }
  Log log;
  EXPECT_EQ(sim::simulate(req, log.truth), "");
  log.obs.pulsesPerRev = p;
  log.obs.tsSec = ts;
  log.obs.t = log.truth.tNominal;
  log.obs.counts = log.truth.counts;
  if (withRef) {
    log.obs.refRpm = log.truth.refRpm;
  }
  return log;
}

an::AnalysisResult diagnose(const an::Observations& obs) {
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  an::AnalysisResult r;
  EXPECT_EQ(an::analyze(obs, opt, r), "");
  // one line per diagnosis, so a change of diagnosis between two builds shows in a diff of the
  // test output (docs/analysis.md, "Speed": the suite before and after a speed change)
  std::printf("DIAGNOSIS %s:", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  for (const auto& s : r.steps) {
    std::printf(" %s", s.added.empty() ? "-" : s.added.c_str());
  }
  std::printf(" | explained=%d error %.4g -> %.4g\n", r.explained ? 1 : 0, r.initial.meanNll, r.final.meanNll);
  return r;
}

double param(const an::AnalysisResult& r, const std::string& effect, const std::string& key) {
  for (const auto& [name, ps] : r.finalParams) {
    if (name == effect) {
      for (const auto& p : ps) {
        if (p.key == key) {
          return p.value;
        }
      }
    }
  }
  ADD_FAILURE() << "no fitted parameter " << effect << "." << key;
  return NAN;
}

std::vector<std::string> accepted(const an::AnalysisResult& r) {
  std::vector<std::string> v;
  for (const auto& s : r.steps) {
    if (!s.added.empty()) {
      v.push_back(s.added);
    }
  }
  return v;
}

// "Near the noise floor": the error's excess over the final model's own floor is a tenth of
// where it started, or below 0.01 nats per sample.
void expectErrorFallsToFloor(const an::AnalysisResult& r) {
  const double floor = std::max(r.final.noiseFloor, 0.0);
  const double excess0 = r.initial.meanNll - floor;
  const double excess1 = r.final.meanNll - floor;
  EXPECT_LT(r.final.meanNll, r.initial.meanNll);
  EXPECT_LE(excess1, std::max(0.1 * excess0, 0.01))
      << "error " << r.initial.meanNll << " -> " << r.final.meanNll << ", floor " << floor;
  EXPECT_TRUE(r.explained) << r.verdict;
}

void expectNothingMissing(const an::AnalysisResult& r) {
  EXPECT_FALSE(r.failure) << r.verdict;
  EXPECT_FALSE(r.explained);
  EXPECT_EQ(r.missingEffect, "");
  EXPECT_TRUE(accepted(r).empty());
}

struct Case {
  const char* name;
  int p;
  double ts;
  double rpm;
  bool ref;
  std::vector<std::string> hidden;
  std::set<std::string> acceptableFirst;  // empty: nothing must be found
  std::size_t samples = 2000;
};

std::ostream& operator<<(std::ostream& o, const Case& c) { return o << c.name; }

class HiddenEffect : public ::testing::TestWithParam<Case> {};

// A tie the counts cannot break is accepted as either name: sampling and edge jitter give the same
// count statistics while sigma times the pulse rate is well below one (docs/analysis.md).
const std::set<std::string> kJitter{"sampling_jitter", "edge_jitter"};

}  // namespace

TEST_P(HiddenEffect, IsNamedFirstAndTheErrorFallsToTheNoiseFloor) {
  const Case& c = GetParam();
  const Log log = simulate(c.p, c.ts, c.rpm, c.ref, c.hidden, c.samples, 11);
  const an::AnalysisResult r = diagnose(log.obs);
  if (c.acceptableFirst.empty()) {
    expectNothingMissing(r);
    return;
  }
  ASSERT_FALSE(r.missingEffect.empty()) << r.verdict;
  EXPECT_TRUE(c.acceptableFirst.count(r.missingEffect) == 1) << "named " << r.missingEffect << "; " << r.verdict;
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps.front().candidates.front().effect, r.missingEffect);  // best first in the ranking
  expectErrorFallsToFloor(r);
}

INSTANTIATE_TEST_SUITE_P(
    Alone, HiddenEffect,
    ::testing::Values(
        Case{"nonuniformity_ref_P18_47rpm", 18, 0.1, 47, true, {"nonuniformity:theta_e=1"}, {"nonuniformity"}},
        // without a reference at 12.4 counts per sample, 2000 samples let BIC prefer a
        // one-parameter jitter (delta BIC 850) over the exact 23-parameter offsets (820)
        // (docs/analysis.md); 6000 samples name nonuniformity
        Case{"nonuniformity_noref_P24_311rpm",
             24,
             0.125,
             311,
             false,
             {"nonuniformity:theta_e=0.8"},
             {"nonuniformity"},
             6000},
        Case{"acceleration_noref_P18_47rpm", 18, 0.1, 47, false, {"acceleration:rate=0.5"}, {"acceleration"}},
        Case{"acceleration_noref_P30_ramp_down", 30, 0.125, 400, false, {"acceleration:rate=-0.8"}, {"acceleration"}},
        Case{"speed_ripple_noref_P18_47rpm", 18, 0.1, 47, false, {"speed_ripple:k=2,fraction=0.02"}, {"speed_ripple"}},
        Case{"speed_ripple_instant_ref_P24_613rpm",
             24,
             0.125,
             613,
             true,
             {"speed_ripple:k=3,fraction=0.01"},
             {"speed_ripple"}},
        Case{"sampling_jitter_ref_P30_47rpm", 30, 0.125, 47, true, {"sampling_jitter:sigma=0.002"}, kJitter},
        Case{"sampling_jitter_noref_P18_311rpm", 18, 0.1, 311, false, {"sampling_jitter:sigma=0.002"}, kJitter},
        // a whole number of pulses per sample (200 rpm, P 24, Ts 0.125: exactly 10): every
        // boundary sits at the same pulse phase, which a jitter-free fit pulls onto a pulse edge
        Case{"sampling_jitter_whole_count_ref_P24_200rpm",
             24,
             0.125,
             200,
             true,
             {"sampling_jitter:sigma=0.001"},
             kJitter},
        Case{"clock_drift_ref_P18_311rpm", 18, 0.1, 311, true, {"clock_drift:ppm=200"}, {"clock_drift"}},
        Case{"clock_drift_ref_P24_47rpm", 24, 0.125, 47, true, {"clock_drift:ppm=-300"}, {"clock_drift"}},
        Case{"missed_pulses_ref_P30_47rpm", 30, 0.125, 47, true, {"missed_pulses:p=0.01"}, {"missed_pulses"}},
        Case{"missed_pulses_noref_P18_311rpm", 18, 0.1, 311, false, {"missed_pulses:p=0.01"}, {"missed_pulses"}},
        Case{"spurious_pulses_ref_P18_47rpm", 18, 0.1, 47, true, {"spurious_pulses:rate=0.2"}, {"spurious_pulses"}},
        Case{
            "spurious_pulses_noref_P30_47rpm", 30, 0.125, 47, false, {"spurious_pulses:rate=0.2"}, {"spurious_pulses"}},
        Case{"edge_jitter_ref_P24_613rpm", 24, 0.125, 613, true, {"edge_jitter:sigma=0.002"}, kJitter},
        Case{"debounce_ref_P30_47rpm", 30, 0.125, 47, true, {"debounce:min_spacing=0.0553"}, {"debounce"}},
        Case{"debounce_ref_P18_311rpm", 18, 0.1, 311, true, {"debounce:min_spacing=0.0139"}, {"debounce"}},
        Case{"counter_width_ref_P18_311rpm", 18, 0.1, 311, true, {"counter_width:bits=3"}, {"counter_width"}},
        Case{"counter_width_ref_P30_47rpm", 30, 0.125, 47, true, {"counter_width:bits=1"}, {"counter_width"}}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// What the counts cannot show: nothing may be named.
INSTANTIATE_TEST_SUITE_P(NotIdentifiable, HiddenEffect,
                         ::testing::Values(
                             // a true ref_rpm carries the acceleration: the model predicts from it, nothing is missing
                             Case{"acceleration_with_true_ref", 18, 0.1, 47, true, {"acceleration:rate=0.5"}, {}},
                             // at constant speed a clock error, a saturating debounce or a wrapping counter look like
                             // another constant speed when there is no reference
                             Case{"clock_drift_without_ref", 18, 0.1, 311, false, {"clock_drift:ppm=200"}, {}},
                             Case{"debounce_without_ref", 30, 0.125, 47, false, {"debounce:min_spacing=0.0553"}, {}},
                             Case{"counter_width_without_ref", 18, 0.1, 311, false, {"counter_width:bits=3"}, {}},
                             // controls: no effect at all
                             Case{"control_ref_P18_47rpm", 18, 0.1, 47, true, {}, {}},
                             Case{"control_noref_P30_311rpm", 30, 0.125, 311, false, {}, {}},
                             Case{"control_noref_P24_613rpm", 24, 0.125, 613, false, {}, {}}),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// Paired with nonuniformity: both must be found (in either order) and the error must fall.
class HiddenPair : public ::testing::TestWithParam<Case> {};

TEST_P(HiddenPair, BothAreFoundAndTheErrorFalls) {
  const Case& c = GetParam();
  const Log log = simulate(c.p, c.ts, c.rpm, c.ref, c.hidden, c.samples, 5);
  const an::AnalysisResult r = diagnose(log.obs);
  const std::vector<std::string> found = accepted(r);
  EXPECT_TRUE(std::find(found.begin(), found.end(), "nonuniformity") != found.end()) << r.verdict;
  bool other = false;
  for (const std::string& f : found) {
    other = other || c.acceptableFirst.count(f) == 1;
  }
  EXPECT_TRUE(other) << r.verdict;
  expectErrorFallsToFloor(r);
}

INSTANTIATE_TEST_SUITE_P(
    WithNonuniformity, HiddenPair,
    ::testing::Values(
        Case{"acceleration_noref",
             18,
             0.1,
             47,
             false,
             {"nonuniformity:theta_e=1", "acceleration:rate=0.4"},
             {"acceleration"}},
        // a jitter near theta_e hides most of the misplacement: the 23 offsets pay for
        // themselves by BIC only on a longer log (2000 samples leave nonuniformity at delta
        // BIC -86 after the jitter; 6000 at +93)
        Case{"sampling_jitter_ref",
             24,
             0.125,
             211,
             true,
             {"nonuniformity:theta_e=1", "sampling_jitter:sigma=0.0006"},
             kJitter,
             6000},
        Case{
            "clock_drift_ref", 18, 0.1, 311, true, {"nonuniformity:theta_e=1", "clock_drift:ppm=150"}, {"clock_drift"}},
        Case{"missed_pulses_ref",
             30,
             0.125,
             47,
             true,
             {"nonuniformity:theta_e=0.8", "missed_pulses:p=0.01"},
             {"missed_pulses"}},
        Case{"spurious_pulses_noref",
             18,
             0.1,
             47,
             false,
             {"nonuniformity:theta_e=1", "spurious_pulses:rate=0.2"},
             {"spurious_pulses"}},
        Case{"debounce_ref",
             18,
             0.1,
             311,
             true,
             {"nonuniformity:theta_e=1", "debounce:min_spacing=0.0139"},
             {"debounce"}},
        Case{"counter_width_ref",
             18,
             0.1,
             311,
             true,
             {"nonuniformity:theta_e=1", "counter_width:bits=3"},
             {"counter_width"}}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// The hard case: the misplacement never pushes a count outside N..N+1 (phi_rem stays far from 0
// and 360/P), so only the sequence of counts, not their range, shows it.
TEST(HiddenEffectHardCase, MisplacementThatNeverLeavesNToNPlus1IsStillNamed) {
  // x = 1.5173 counts per sample: f = 0.517, e = 2 * 1 deg / 20 deg = 0.1, so f - e > 0 and
  // f + e < 1: eq 20's extra counts cannot occur, yet boundaries sweep every pulse phase
  const double rpm = 1.5173 * 60.0 / (18 * 0.1);
  const Log log = simulate(18, 0.1, rpm, false, {"nonuniformity:theta_e=1"}, 3000, 21);
  for (std::int64_t c : log.obs.counts) {
    ASSERT_TRUE(c == 1 || c == 2) << "the hard case needs counts in N..N+1 only";
  }
  const an::AnalysisResult r = diagnose(log.obs);
  EXPECT_EQ(r.missingEffect, "nonuniformity") << r.verdict;
  expectErrorFallsToFloor(r);
}

// Fitted parameters against the truth, with the tolerance stated in each test.
TEST(HiddenEffectParameters, PulseOffsetsMatchTheSimulatedOnesWithinTheirErrors) {
  const Log log = simulate(18, 0.1, 47, false, {"nonuniformity:theta_e=1"}, 3000, 11);
  const an::AnalysisResult r = diagnose(log.obs);
  ASSERT_EQ(r.missingEffect, "nonuniformity");
  ASSERT_EQ(r.offsetsDeg.size(), 18U);
  // the fitted offsets are relative to their mean and labelled from an arbitrary pulse: align
  // by the cyclic shift that fits best, then every offset within 3 standard errors + 0.05 deg
  std::vector<double> truth = log.truth.offsetsDeg;
  double mean = 0.0;
  for (double v : truth) {
    mean += v;
  }
  mean /= 18.0;
  for (double& v : truth) {
    v -= mean;
  }
  double bestRms = INFINITY;
  int bestShift = 0;
  for (int s = 0; s < 18; ++s) {
    double e = 0.0;
    for (int k = 0; k < 18; ++k) {
      const double d = r.offsetsDeg[static_cast<std::size_t>(k)] - truth[static_cast<std::size_t>((k + s) % 18)];
      e += d * d;
    }
    if (e < bestRms) {
      bestRms = e;
      bestShift = s;
    }
  }
  for (int k = 0; k < 18; ++k) {
    const double d = r.offsetsDeg[static_cast<std::size_t>(k)] - truth[static_cast<std::size_t>((k + bestShift) % 18)];
    EXPECT_LE(std::fabs(d), 3.0 * r.offsetErrDeg[static_cast<std::size_t>(k)] + 0.05) << "pulse " << k;
  }
  // theta_e (the largest |offset| about the mean): the largest of 18 noisy offsets is biased
  // upwards by up to their error, so within 3 of the largest standard errors + 0.05 deg
  double trueThetaE = 0.0;
  double maxErr = 0.0;
  for (int k = 0; k < 18; ++k) {
    trueThetaE = std::max(trueThetaE, std::fabs(truth[static_cast<std::size_t>(k)]));
    maxErr = std::max(maxErr, r.offsetErrDeg[static_cast<std::size_t>(k)]);
  }
  EXPECT_LT(maxErr, 0.25);  // 3000 samples at 47 rpm pin every offset to a quarter of theta_e
  EXPECT_NEAR(param(r, "nonuniformity", "theta_e"), trueThetaE, 3.0 * maxErr + 0.05);
}

TEST(HiddenEffectParameters, SamplingJitterSigma) {
  // sigma within 20 % (thousands of boundary crossings)
  const an::AnalysisResult r = diagnose(simulate(18, 0.1, 311, true, {"sampling_jitter:sigma=0.002"}, 2000, 3).obs);
  const std::string name = r.missingEffect;
  ASSERT_TRUE(kJitter.count(name) == 1) << r.verdict;
  EXPECT_NEAR(param(r, name, "sigma"), 0.002, 0.0004);
}

TEST(HiddenEffectParameters, ClockDriftPpm) {
  // ppm within 10 ppm
  const an::AnalysisResult r = diagnose(simulate(18, 0.1, 311, true, {"clock_drift:ppm=200"}, 2000, 3).obs);
  ASSERT_EQ(r.missingEffect, "clock_drift");
  EXPECT_NEAR(param(r, "clock_drift", "ppm"), 200.0, 10.0);
}

TEST(HiddenEffectParameters, MissedPulsesP) {
  // p within 35 % (about 180 lost pulses: binomial spread about 7 %)
  const an::AnalysisResult r = diagnose(simulate(18, 0.1, 311, true, {"missed_pulses:p=0.01"}, 2000, 3).obs);
  ASSERT_EQ(r.missingEffect, "missed_pulses");
  EXPECT_NEAR(param(r, "missed_pulses", "p"), 0.01, 0.0035);
}

TEST(HiddenEffectParameters, SpuriousPulsesRate) {
  // rate within 35 % (about 40 extra pulses)
  const an::AnalysisResult r = diagnose(simulate(18, 0.1, 47, true, {"spurious_pulses:rate=0.2"}, 2000, 3).obs);
  ASSERT_EQ(r.missingEffect, "spurious_pulses");
  EXPECT_NEAR(param(r, "spurious_pulses", "rate"), 0.2, 0.07);
}

TEST(HiddenEffectParameters, SpeedRippleKAndFraction) {
  // k exact, amplitude within 25 %
  const an::AnalysisResult r = diagnose(simulate(18, 0.1, 47, false, {"speed_ripple:k=2,fraction=0.02"}, 2000, 3).obs);
  ASSERT_EQ(r.missingEffect, "speed_ripple");
  EXPECT_EQ(param(r, "speed_ripple", "k"), 2.0);
  EXPECT_NEAR(param(r, "speed_ripple", "fraction"), 0.02, 0.005);
}

TEST(HiddenEffectParameters, AccelerationRate) {
  // ramp rate within 2 %
  const an::AnalysisResult r = diagnose(simulate(18, 0.1, 47, false, {"acceleration:rate=0.5"}, 2000, 3).obs);
  ASSERT_EQ(r.missingEffect, "acceleration");
  EXPECT_NEAR(param(r, "acceleration", "rate"), 0.5, 0.01);
}

TEST(HiddenEffectParameters, DebounceDeadTime) {
  // the dead time: at constant speed every value between one and two pulse spacings keeps
  // every other pulse, so the counts bracket it there and no closer
  const an::AnalysisResult r = diagnose(simulate(18, 0.1, 311, true, {"debounce:min_spacing=0.0139"}, 2000, 3).obs);
  ASSERT_EQ(r.missingEffect, "debounce");
  const double spacing = 60.0 / (311.0 * 18.0);
  EXPECT_GT(param(r, "debounce", "min_spacing"), spacing);
  EXPECT_LT(param(r, "debounce", "min_spacing"), 2.0 * spacing);
}

TEST(HiddenEffectParameters, CounterWidthBits) {
  // the counter width: any width from the smallest that holds the logged counts up to the
  // true one explains the log equally; the analysis reports the smallest
  const an::AnalysisResult r = diagnose(simulate(18, 0.1, 311, true, {"counter_width:bits=3"}, 2000, 3).obs);
  ASSERT_EQ(r.missingEffect, "counter_width");
  const double bits = param(r, "counter_width", "bits");
  EXPECT_LE(bits, 3.0);
  EXPECT_GE(bits, 2.0);
}
