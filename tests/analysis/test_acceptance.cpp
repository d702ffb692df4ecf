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
#include <set>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/structure_test.hpp"
#include "test_data_log.hpp"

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

/// P evenly spaced pulses, the wheel at `rpm` from phaseDeg; pulse j (the j-th after angle 0) is
/// dropped when it is in `dropped`. ref_rpm is the true speed.
an::Observations missedLog(int p, double rpm, std::size_t n, const std::set<std::int64_t>& dropped, double phaseDeg) {
  an::Observations o;
  o.pulsesPerRev = p;
  o.tsSec = 0.1;
  const double spacing = 360.0 / p;
  auto passed = [&](std::size_t i) {
    return static_cast<std::int64_t>(std::floor((phaseDeg + 6.0 * rpm * 0.1 * static_cast<double>(i)) / spacing));
  };
  for (std::size_t i = 1; i <= n; ++i) {
    std::int64_t c = 0;
    for (std::int64_t j = passed(i - 1) + 1; j <= passed(i); ++j) {
      c += dropped.count(j) == 0 ? 1 : 0;
    }
    o.t.push_back(0.1 * static_cast<double>(i));
    o.counts.push_back(c);
    o.refRpm.push_back(rpm);
  }
  return o;
}

/// The sample (1-based) in which pulse j passes, for missedLog's wheel.
std::size_t sampleOfPulse(int p, double rpm, std::int64_t j, double phaseDeg) {
  const double t = (static_cast<double>(j) * 360.0 / p - phaseDeg) / (6.0 * rpm);
  return static_cast<std::size_t>(std::ceil(t / 0.1));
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

TEST(Acceptance, AGainFromRefittingTheModelIsNotTheCandidates) {
  // sampling jitter 2 ms, P 18, 1500 rpm, 3 000 samples, from speed_logs.py (tests/data/README.md):
  // the jitter is accepted first, but its fit stops short of its optimum, so every candidate after
  // it (a clock drift of 0 +- 0.2 ppm, an edge jitter of 0.002 deg, a counter that never wraps)
  // gained about 95 of delta BIC by refitting the jitter: the gain is the refit's, not theirs
  const an::Observations obs = an::testing::readDataLog("jitter_P18_1500rpm_3000.csv");
  ASSERT_FALSE(HasFailure());
  const an::AnalysisResult r = diagnose(obs);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps.front().added, "sampling_jitter") << r.verdict;
  int refitOnly = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i) {
    EXPECT_EQ(r.steps[i].added, "") << "step " << i + 1 << ": " << r.verdict;
    for (const auto& c : r.steps[i].candidates) {
      refitOnly += c.notOwnGain ? 1 : 0;
      if (c.notOwnGain) {
        EXPECT_LE(c.ownDeltaBic, 10.0) << c.evidence;
        EXPECT_GT(c.deltaBic, 10.0) << c.evidence;
      }
    }
  }
  EXPECT_GE(refitOnly, 1) << r.verdict;
  // the better refit itself is kept: no effect, no parameter, a lower error
  EXPECT_LT(r.final.meanNll, r.steps.front().errorAfter) << r.verdict;
}

TEST(Acceptance, ARareFailureAwayFromTheCentreIsScreenedWhereItLives) {
  // 10 rpm, P 18: 0.3 pulses per sample over 20 000 samples; 16 pulses are lost, all outside the
  // central 6 000 samples where a long log's candidates are screened. Before, every candidate
  // gained nothing on the clean block and the log got no diagnosis.
  const int p = 18;
  const double rpm = 10.0;
  const std::size_t n = 20'000;
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::int64_t> pulse(1, static_cast<std::int64_t>(n * 3 / 10) - 1);
  std::set<std::int64_t> dropped;
  while (dropped.size() < 16) {
    const std::int64_t j = pulse(rng);
    const std::size_t s = sampleOfPulse(p, rpm, j, 3.7);
    if (s < 7'000 || s > 13'000) {
      dropped.insert(j);
    }
  }
  const an::AnalysisResult r = diagnose(missedLog(p, rpm, n, dropped, 3.7));
  EXPECT_TRUE(r.failure) << r.verdict;
  EXPECT_EQ(r.missingEffect, "missed_pulses") << r.verdict;
}

TEST(Acceptance, AFewSlipsSharingAPulseByChanceAreStillRandom) {
  // 10 rpm, P 36, 20 000 samples: 25 pulses lost at random times, 5 of them the same pulse of the
  // 36. By chance alone some pulse gets 5 of 25 about once in 40 logs (the Poisson tail of 5 at a
  // mean of 0.69, times 36); the normal score test made it z = 7 and called the loss tied to that
  // pulse. The exact tail does not contradict "at random".
  const int p = 36;
  const double rpm = 10.0;
  const std::size_t n = 20'000;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int64_t> pulse(1, static_cast<std::int64_t>(n * 6 / 10) - 1);
  std::set<std::int64_t> dropped;
  int onEight = 0;
  while (dropped.size() < 25) {
    const std::int64_t j = pulse(rng);
    const bool eight = j % p == 8;
    if (dropped.count(j) != 0 || (eight ? onEight >= 5 : dropped.size() - onEight >= 20)) {
      continue;
    }
    dropped.insert(j);
    onEight += eight ? 1 : 0;
  }
  while (onEight < 5) {
    const std::int64_t j = (pulse(rng) / p) * p + 8;
    if (j > 0 && dropped.insert(j).second) {
      ++onEight;
    }
  }
  const an::AnalysisResult r = diagnose(missedLog(p, rpm, n, dropped, 3.7));
  EXPECT_EQ(r.missingEffect, "missed_pulses") << r.verdict;
  const an::Candidate* mp = candidate(r, "missed_pulses");
  ASSERT_NE(mp, nullptr);
  EXPECT_FALSE(mp->contradicted) << mp->evidence;
}
