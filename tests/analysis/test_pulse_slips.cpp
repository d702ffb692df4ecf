// Slip channels that depend on which pulses pass (issue 13, part 2): an effect tied to one pulse
// index, written in its own file (docs/tutorial/chattering_magnet.cpp, compiled into this test as a
// user would add it), gets the pulses of each sample from the engine without an engine change.
// The forward pass with such a channel is checked against brute-force enumeration, a channel of
// scope Sample sees the log's history, and the chattering magnet's q is recovered on a log from
// an independent generator (below, not the simulator).
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "brute_force_likelihood.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/registry.hpp"

namespace rwtacho::effects {
const Effect& chatteringMagnetEffect();  // docs/tutorial/chattering_magnet.cpp
}

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

using an::test::kFloor;
using an::test::kFloorSlips;
using an::test::logBinomialPmf;

std::unique_ptr<fx::ModelTerm> magnet(const std::map<std::string, std::string>& values) {
  auto t = fx::chatteringMagnetEffect().makeTerm();
  EXPECT_EQ(t->setFixed(fx::Params(values)), "");
  return t;
}

/// A wheel at constant speed from angle startDeg: pulse j at j * 360/P deg; each pass of pulse
/// `mark` adds one count with probability q. Sample n counts the edges in ((n-1) Ts, n Ts].
an::Observations markLog(int p, double rpm, std::size_t n, int mark, double q, double startDeg, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  an::Observations o;
  o.pulsesPerRev = p;
  o.tsSec = 0.1;
  const double spacing = 360.0 / p;
  auto lastPulse = [&](std::size_t i) {
    return static_cast<std::int64_t>(std::floor((startDeg + 6.0 * rpm * 0.1 * static_cast<double>(i)) / spacing));
  };
  std::int64_t prev = lastPulse(0);
  for (std::size_t i = 1; i <= n; ++i) {
    const std::int64_t j = lastPulse(i);
    std::int64_t c = j - prev;
    for (std::int64_t k = prev + 1; k <= j; ++k) {
      if (((k % p) + p) % p == mark && u01(rng) < q) {
        ++c;
      }
    }
    o.t.push_back(0.1 * static_cast<double>(i));
    o.counts.push_back(c);
    o.refRpm.push_back(rpm);
    prev = j;
  }
  return o;
}

}  // namespace

TEST(PulseSlips, ForwardPassWithAPulseTiedChannelEqualsBruteForceEnumeration) {
  // 47 rpm, P 18: 1.4 pulses per sample over 169 deg; pulse 4 (at 80 deg) passes once and
  // makes its edge twice
  const double q = 0.1;
  const int mark = 4;
  const an::Observations obs = markLog(18, 47.0, 6, mark, 1.0, 5.0, 1);
  const an::Observations ideal = markLog(18, 47.0, 6, mark, 0.0, 5.0, 1);
  std::int64_t extra = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    extra += obs.counts[i] - ideal.counts[i];
  }
  ASSERT_EQ(extra, 1);
  an::Engine e(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(magnet({{"pulse", "4"}, {"q", "0.1"}}));
  e.setTerms(std::move(terms));
  e.fitAll();
  const double engineLl = e.logLikelihood();
  const std::vector<double>& u = e.trajectory();
  ASSERT_EQ(u.size(), obs.size() + 1);
  std::vector<std::int64_t> pred(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    pred[i] = static_cast<std::int64_t>(std::floor(u[i]));
  }
  // P(delta | pulses a+1..a+m pass): -Binomial(passes of pulse 4, q), with the engine's floor
  auto slip = [&](std::int64_t a, std::int64_t m, std::int64_t delta) {
    std::int64_t passes = 0;
    for (std::int64_t k = a + 1; k <= a + m; ++k) {
      passes += (((k % 18) + 18) % 18 == mark) ? 1 : 0;
    }
    const std::int64_t x = -delta;
    const double pm = (x >= 0 && x <= passes) ? std::exp(logBinomialPmf(passes, x, q)) : 0.0;
    const double keep = 1.0 - kFloor * 2.0 * kFloorSlips;
    return keep * pm + ((delta != 0 && std::abs(delta) <= kFloorSlips) ? kFloor : 0.0);
  };
  const double total = an::test::enumeratedLikelihood(pred, obs.counts, slip);
  ASSERT_GT(total, 0.0);
  EXPECT_NEAR(engineLl, std::log(total), 1e-4) << "engine " << engineLl << ", enumeration " << std::log(total);
  // the double count is explained by pulse 4 at the cost of q, not by the floor: another pulse
  // would leave it to the 1e-6 floor
  EXPECT_GT(engineLl, std::log(q) - 1.0);
  an::Engine wrong(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> other;
  other.push_back(magnet({{"pulse", "9"}, {"q", "0.1"}}));
  wrong.setTerms(std::move(other));
  wrong.fitAll();
  EXPECT_LT(wrong.logLikelihood(), std::log(kFloor) + 1.0);
}

namespace {

/// missed_pulses' distribution, declared of scope Sample, recording what the engine shows it.
class HistoryChannel final : public fx::SlipChannel {
 public:
  double p = 0.05;
  mutable std::size_t calls = 0;
  mutable std::size_t badHistory = 0;
  const std::vector<std::int64_t>* counts = nullptr;
  const std::vector<double>* times = nullptr;
  fx::SlipScope scope() const override { return fx::SlipScope::Sample; }
  void deltaPmf(std::int64_t m, double, int h, double* pmf) const override {
    for (int d = 0; d <= h && d <= m; ++d) {
      pmf[h + d] = std::exp(logBinomialPmf(std::max<std::int64_t>(m, 0), d, p));
    }
    if (m <= 0) {
      pmf[h] = 1.0;
    }
  }
  double deltaSpread(std::int64_t m, double) const override {
    const double mm = static_cast<double>(std::max<std::int64_t>(m, 0));
    return mm * p + std::sqrt(mm * p * (1.0 - p));
  }
  void deltaPmfAt(const fx::SlipSample& s, int h, double* pmf) const override {
    ++calls;
    // the sample's history is the log's counts before it, and its time is the log's
    bool ok = s.counts != nullptr && s.sample < counts->size() && (*times)[s.sample] == s.tSec;
    for (std::size_t i = 0; ok && i < s.sample; ++i) {
      ok = s.counts[i] == (*counts)[i];
    }
    badHistory += ok ? 0 : 1;
    deltaPmf(s.truePulses, s.tsSec, h, pmf);
  }
};

class HistoryTerm final : public fx::ModelTerm {
 public:
  explicit HistoryTerm(HistoryChannel* ch) : ch_(ch) { fixed_ = true; }
  const fx::Effect& effect() const override { return *fx::findEffect("missed_pulses"); }
  std::unique_ptr<fx::ModelTerm> clone() const override { return std::make_unique<HistoryTerm>(ch_); }
  std::string setFixed(const fx::Params&) override { return ""; }
  void contribute(fx::ModelSlots& s) override { s.slips.push_back(ch_); }
  void fit(fx::FitContext&) override {}
  int degreesOfFreedom(int) const override { return 0; }
  std::vector<fx::FittedParam> fitted(const fx::FitContext&) const override { return {}; }
  std::string evidence(const fx::FitContext&) const override { return ""; }

 private:
  HistoryChannel* ch_;
};

}  // namespace

TEST(PulseSlips, AChannelOfScopeSampleSeesTheHistoryAndScoresLikeItsCountOnlyTwin) {
  // a 47 rpm log with one pulse dropped: the same distribution through the engine's count-only
  // tables (missed_pulses) and through the per-sample path must give the same likelihood
  an::Observations obs = markLog(18, 47.0, 40, 0, 0.0, 5.0, 1);
  obs.counts[17] -= 1;
  HistoryChannel ch;
  ch.counts = &obs.counts;
  ch.times = &obs.t;
  an::Engine bySample(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(std::make_unique<HistoryTerm>(&ch));
  bySample.setTerms(std::move(terms));
  bySample.fitAll();
  an::Engine byCount(obs);
  std::vector<std::unique_ptr<fx::ModelTerm>> plain;
  auto t = an::makeTerm("missed_pulses");
  ASSERT_EQ(t->setFixed(fx::Params(std::map<std::string, std::string>{{"p", "0.05"}})), "");
  plain.push_back(std::move(t));
  byCount.setTerms(std::move(plain));
  byCount.fitAll();
  EXPECT_NEAR(bySample.logLikelihood(), byCount.logLikelihood(), 1e-9);
  EXPECT_GT(ch.calls, obs.size());
  EXPECT_EQ(ch.badHistory, 0U);
}

TEST(PulseSlips, ChatteringMagnetsQIsRecoveredWithinItsStandardError) {
  // 911 rpm, P 18, Ts 0.1 s (15.2 pulses per sample), 20 000 samples with ref_rpm; pulse 7 makes
  // a second edge with probability 0.02 (one extra count in about 60 samples)
  const double qTrue = 0.02;
  const an::Observations obs = markLog(18, 911.0, 20000, 7, qTrue, 3.0, 5);
  // the doubles this log actually has, per pass of pulse 7: the maximum-likelihood q
  const an::Observations ideal = markLog(18, 911.0, 20000, 7, 0.0, 3.0, 5);
  double extra = 0.0;
  double pulses = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    extra += static_cast<double>(obs.counts[i] - ideal.counts[i]);
    pulses += static_cast<double>(ideal.counts[i]);
  }
  const double qLog = extra / (pulses / 18.0);
  an::Engine base(obs);
  base.fitAll();
  const an::Evaluation before = base.evaluate();
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  terms.push_back(fx::chatteringMagnetEffect().makeTerm());
  const std::unique_ptr<an::Engine> full = base.fork(std::move(terms));
  full->fitAll();
  const an::Evaluation after = full->evaluate(true);
  const std::vector<fx::FittedParam> f = full->terms()[0]->fitted(*full);
  ASSERT_EQ(f.size(), 2U);
  const double q = f[1].value;
  const double se = f[1].uncertainty;
  ASSERT_GT(se, 0.0);
  EXPECT_LT(se, 0.2 * qTrue);  // the log is long enough to pin q
  EXPECT_LE(std::fabs(q - qTrue), se) << "q = " << q << " +- " << se << ", true " << qTrue;
  EXPECT_LT(std::fabs(q - qLog), 0.1 * se) << "q = " << q << ", the log's own rate " << qLog;
  // the pulse the term picked is the one the extra counts come with: the error falls from the
  // paper model's floor-priced slips to the model's own noise floor (the binomial's entropy)
  EXPECT_GT(before.meanNll, 0.3);
  EXPECT_LT(after.meanNll, after.noiseFloor + 0.01);
  std::cout << "q = " << q << " +- " << se << " (true " << qTrue << ", the log's " << qLog << "), pulse " << f[0].value
            << ", error " << before.meanNll << " -> " << after.meanNll << " nats/sample (floor " << after.noiseFloor
            << ")\n";
}
