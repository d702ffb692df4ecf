// A sampling jitter is a time error of the sample instants: its size in seconds does not depend on
// the wheel's speed. At 6000 rpm and P 36 (3600 pulses/s) a 1 ms jitter spreads each boundary
// over 3.6 pulse spacings (issue 13, the grid's sampling-jitter log at P 36, 6000 rpm): the fit
// must reach it, and the diagnosis with ref_rpm must name it and explain the log. The log is
// written here by an independent calculation (a wheel at constant speed, evenly spaced pulses,
// the counts between the true, jittered instants), not by the simulator.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <gtest/gtest.h>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/model_term.hpp"
#include "rwtacho/effects/params.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

/// P evenly spaced pulses, the wheel at `rpm` from angle phaseDeg at t = 0; the true n-th instant
/// is n Ts plus a normal error of sigmaSec (the log keeps n Ts); ref_rpm is the true speed.
an::Observations samplingJitterLog(int p, double rpm, std::size_t n, double sigmaSec, unsigned seed) {
  an::Observations o;
  o.pulsesPerRev = p;
  o.tsSec = 0.1;
  const double spacing = 360.0 / p;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> err(0.0, sigmaSec);
  auto passed = [&](double t) { return static_cast<std::int64_t>(std::floor((3.7 + 6.0 * rpm * t) / spacing)); };
  std::int64_t before = passed(err(rng));
  for (std::size_t i = 1; i <= n; ++i) {
    const std::int64_t now = passed(0.1 * static_cast<double>(i) + err(rng));
    o.t.push_back(0.1 * static_cast<double>(i));
    o.counts.push_back(now - before);
    o.refRpm.push_back(rpm);
    before = now;
  }
  return o;
}

double fittedSigma(const fx::ModelTerm& t, const an::Engine& e) {
  for (const fx::FittedParam& f : t.fitted(e)) {
    if (f.key == "sigma") {
      return f.value;
    }
  }
  return -1.0;
}

}  // namespace

// The jitter's search once stopped at two pulse periods (0.56 ms at 3600 pulses/s): a 1 ms jitter
// was fitted as 0.56 ms. Its size is found wherever it lies below a quarter of the sample period.
TEST(JitterAtSpeed, ASamplingJitterOfSeveralPulseSpacingsIsFittedAtItsSize) {
  struct Case {
    int p;
    double rpm;
    double sigma;
  };
  for (const Case& c : {Case{36, 6000.0, 0.001}, Case{18, 1500.0, 0.006}}) {
    SCOPED_TRACE(std::to_string(c.p) + " " + std::to_string(c.rpm) + " " + std::to_string(c.sigma));
    const an::Observations obs = samplingJitterLog(c.p, c.rpm, 1500, c.sigma, 11);
    an::Engine e(obs);
    std::vector<std::unique_ptr<fx::ModelTerm>> terms;
    terms.push_back(an::makeTerm("sampling_jitter"));
    e.setTerms(std::move(terms));
    e.fitAll();
    const double s = fittedSigma(*e.terms().front(), e);
    // 1 500 samples: the relative standard error of sigma is about 1 / sqrt(2 * 1500) = 2 %
    EXPECT_NEAR(s, c.sigma, 0.1 * c.sigma);
  }
}

// The noise floor is what the model itself expects its error to be. With the jitter at its true
// size (fixed, not fitted), the error of the generating model lies at the floor within sampling
// noise; once the floor summed the counts only within the slips' reach (+-3 of the logged count)
// while a 3.6-spacing spread moves a count by +-15: 1.8 nats/sample against an error of 2.7.
TEST(JitterAtSpeed, TheTrueModelsErrorIsAtItsNoiseFloorWhenTheJitterSpansSeveralSpacings) {
  const an::Observations obs = samplingJitterLog(36, 6000.0, 1500, 0.001, 11);
  an::Engine e(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(an::makeTerm("sampling_jitter"));
  fx::Params sigma;
  sigma.set("sigma", "0.001");
  ASSERT_EQ(terms.back()->setFixed(sigma), "");
  e.setTerms(std::move(terms));
  e.fitAll();
  const an::Evaluation ev = e.evaluate(true);
  std::printf("error %.4f, floor %.4f\n", ev.meanNll, ev.noiseFloor);
  // the mean of 1 500 per-sample errors of spread about 1 nat: a standard error near 0.03
  EXPECT_NEAR(ev.meanNll, ev.noiseFloor, 0.1);
}

// The diagnosis with ref_rpm names the jitter and explains the log in one step, so the second
// diagnosis without ref_rpm (minutes at this speed, before issue 13's eighth round) does not run.
TEST(JitterAtSpeed, TheDiagnosisAt6000RpmNamesTheJitterWithTheReference) {
  const an::Observations obs = samplingJitterLog(36, 6000.0, 1500, 0.001, 11);
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  an::AnalysisResult r;
  ASSERT_EQ(an::analyze(obs, opt, r), "");
  std::printf("VERDICT %s\n", r.verdict.c_str());
  ASSERT_GE(r.steps.size(), 1U);
  EXPECT_EQ(r.steps[0].added, "sampling_jitter");
  EXPECT_TRUE(r.explained);
  EXPECT_FALSE(r.rerun.ran);
}
