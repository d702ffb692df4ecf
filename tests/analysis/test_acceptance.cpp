// No catch-all acceptance (issue 13, part 2): a candidate is accepted only for a gain that is its
// own and a claim the log does not contradict, and the verdict names the candidates the log cannot
// tell apart. The logs are written here by an independent calculation (a wheel at constant speed,
// pulses at whole multiples of the spacing, the counts between the true sampling instants), not by
// the simulator.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/structure_test.hpp"

namespace an = rwtacho::analysis;

namespace {

/// P pulses per revolution, evenly spaced; the wheel at `rpm` from angle phaseDeg at t = 0. The
/// OBC's clock runs slow by `ppm`: its n-th instant is at n Ts (1 + ppm 1e-6) while the log keeps
/// n Ts. Each count is taken modulo 2^bits when bits > 0. ref_rpm is the true speed.
an::Observations constantSpeedLog(int p, double rpm, std::size_t n, double ppm, int bits, double phaseDeg) {
  an::Observations o;
  o.pulsesPerRev = p;
  o.tsSec = 0.1;
  const double spacing = 360.0 / p;
  auto passed = [&](std::size_t i) {
    const double t = 0.1 * static_cast<double>(i) * (1.0 + ppm * 1e-6);
    return static_cast<std::int64_t>(std::floor((phaseDeg + 6.0 * rpm * t) / spacing));
  };
  for (std::size_t i = 1; i <= n; ++i) {
    std::int64_t c = passed(i) - passed(i - 1);
    if (bits > 0) {
      c %= std::int64_t{1} << bits;
    }
    o.t.push_back(0.1 * static_cast<double>(i));
    o.counts.push_back(c);
    o.refRpm.push_back(rpm);
  }
  return o;
}

an::AnalysisResult diagnose(const an::Observations& obs, std::size_t screenSamples = 5'000,
                            std::size_t screenAbove = 12'000) {
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  opt.screenSamples = screenSamples;
  opt.screenAboveSamples = screenAbove;
  an::AnalysisResult r;
  EXPECT_EQ(an::analyze(obs, opt, r), "");
  std::printf("VERDICT %s: %s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(), r.verdict.c_str());
  return r;
}

const an::Candidate* candidate(const an::AnalysisResult& r, const std::string& name) {
  for (const auto& s : r.steps) {
    for (const auto& c : s.candidates) {
      if (c.effect == name) {
        return &c;
      }
    }
  }
  return nullptr;
}

}  // namespace

TEST(Acceptance, EventsAtASteadyPaceAreTooRegularToBeRandom) {
  // 108 events over 20 000 samples: one every 185 samples, against a Poisson stream of the same rate
  const std::size_t n = 20'000;
  const double rate = 108.0 / static_cast<double>(n);
  std::vector<double> expected(n, rate);
  std::vector<double> steady(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    steady[i] = std::floor(rate * static_cast<double>(i + 1)) - std::floor(rate * static_cast<double>(i));
  }
  const an::StructureTest even = an::tooRegularTest("time", steady, expected);
  ASSERT_TRUE(even.tested);
  EXPECT_TRUE(even.structured) << even.chi2 << " on " << even.dof << ", p = " << even.pValue;
  EXPECT_LT(even.pValue, 1e-6);
  // random events at the same rate, and random events whose counts vary less than Poisson's (a
  // Bernoulli per sample with mean 0.6: variance 0.24, the least an integer count with that mean
  // can have), are not flagged in 20 draws each
  std::mt19937_64 rng(7);
  int flagged = 0;
  for (int k = 0; k < 20; ++k) {
    std::poisson_distribution<int> pois(rate);
    std::bernoulli_distribution bern(0.6);
    std::vector<double> a(n);
    std::vector<double> b(n);
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = pois(rng);
      b[i] = bern(rng) ? 1.0 : 0.0;
    }
    flagged += an::tooRegularTest("time", a, expected).structured ? 1 : 0;
    flagged += an::tooRegularTest("time", b, std::vector<double>(n, 0.6)).structured ? 1 : 0;
  }
  EXPECT_EQ(flagged, 0);
  // the far lower tail is computed, not 1 - (1 - p)
  EXPECT_NEAR(an::chiSquareCdf(0.894, 19) / 2.8e-10, 1.0, 0.05);
  EXPECT_NEAR(an::chiSquareCdf(2.0, 2), 1.0 - std::exp(-1.0), 1e-12);
}

TEST(Acceptance, ASamplingClockOffByASteadyRateIsNotRandomSpuriousPulses) {
  // P 36, 300 rpm, a clock 300 ppm slow, 20 000 samples (the benchmark grid's case): 18 pulses per
  // sample and one more every 185 samples, as steady as a clock. Long logs screen the candidates
  // on a central block of 1 000 samples first; there the drift's fit does not find its narrow
  // optimum and spurious pulses at a constant rate gain most. Their claim "at random" must be
  // tested, and these extra pulses are far too even for it.
  const an::Observations obs = constantSpeedLog(36, 300.0, 20'000, 300.0, 0, 3.7);
  const an::AnalysisResult r = diagnose(obs);
  EXPECT_NE(r.missingEffect, "spurious_pulses") << r.verdict;
  const an::Candidate* sp = candidate(r, "spurious_pulses");
  ASSERT_NE(sp, nullptr);
  if (sp->deltaBic > 10.0 && !sp->screened) {
    EXPECT_TRUE(sp->contradicted) << sp->evidence;
    EXPECT_NE(sp->evidence.find("steady pace"), std::string::npos) << sp->evidence;
  }
}

TEST(Acceptance, TwoEffectsTheLogCannotTellApartAreBothNamed) {
  // P 36, 300 rpm: exactly 18 pulses in every sample. A 4-bit counter logs 18 mod 16 = 2 in every
  // sample, and a debounce that keeps one pulse in 9 logs the same 2: at one constant speed the
  // log cannot tell them apart, and the verdict must say so instead of naming one
  const an::Observations obs = constantSpeedLog(36, 300.0, 1'500, 0.0, 4, 3.7);
  for (std::int64_t c : obs.counts) {
    ASSERT_EQ(c, 2);
  }
  const an::AnalysisResult r = diagnose(obs);
  ASSERT_FALSE(r.steps.empty());
  ASSERT_FALSE(r.steps.front().added.empty()) << r.verdict;
  const std::string other = r.steps.front().added == "debounce" ? "counter_width" : "debounce";
  ASSERT_EQ(r.steps.front().aliases.size(), 1U) << r.verdict;
  EXPECT_EQ(r.steps.front().aliases.front(), other) << r.verdict;
  EXPECT_NE(r.verdict.find("cannot tell them apart"), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find(other), std::string::npos) << r.verdict;
}
