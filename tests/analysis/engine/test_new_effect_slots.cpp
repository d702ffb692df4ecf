// The edge filter and counter slots (include/rwtacho/effects/model_term.hpp) as a user fills them
// for effects the library does not have, with no engine change: a decimal counter that wraps at
// 10 (not a power of two, so no counter_width can stand in) and an input that never sees one
// magnet. Each log is written here by a direct count of the pulses (not the simulator); with the
// term the engine predicts every count and the pulses behind it, without it it cannot.
#include <cmath>
#include <gtest/gtest.h>
#include <memory>
#include <vector>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

constexpr int kP = 18;
constexpr double kRpm = 410.0;  // 12.3 pulses per sample at Ts 0.1 s (P 18)
constexpr int kDeadMagnet = 5;

class DecimalCounter final : public fx::CounterModel {
 public:
  std::int64_t unwrap(std::int64_t logged, double expected) const override {
    const double w = std::round((expected - static_cast<double>(logged)) / 10.0);
    return logged + 10 * static_cast<std::int64_t>(std::max(0.0, w));
  }
  double wrap(double expected) const override { return std::fmod(expected, 10.0); }
};

class DeadMagnet final : public fx::EdgeFilter {
 public:
  bool accept(const fx::EdgeFilterContext& c, std::vector<std::int64_t>& accepted, std::vector<std::int64_t>& before,
              std::int64_t& base) const override {
    base = c.pulses.index(c.u[0]) + 1;
    std::int64_t n = base;
    before.assign(c.boundaries, base - 1);
    for (std::size_t b = 1; b < c.boundaries; ++b) {
      for (std::int64_t j = c.pulses.index(c.u[b - 1]) + 1; j <= c.pulses.index(c.u[b]); ++j) {
        if (((j % kP) + kP) % kP != kDeadMagnet) {
          accepted.push_back(j);
          ++n;
        }
      }
      before[b] = n - 1;
    }
    return true;
  }
};

/// A fixed term with no parameters that hands the engine one counter or one edge filter.
class SlotTerm final : public fx::ModelTerm {
 public:
  SlotTerm(const fx::CounterModel* c, const fx::EdgeFilter* f) : counter_(c), filter_(f) { fixed_ = true; }
  const fx::Effect& effect() const override { return *fx::findEffect("counter_width"); }
  std::unique_ptr<fx::ModelTerm> clone() const override { return std::make_unique<SlotTerm>(counter_, filter_); }
  std::string setFixed(const fx::Params&) override { return ""; }
  void contribute(fx::ModelSlots& s) override {
    s.counter = counter_;
    s.edgeFilter = filter_;
  }
  void fit(fx::FitContext&) override {}
  bool fittedByStructure() const override { return true; }
  int degreesOfFreedom(int) const override { return 0; }
  std::vector<fx::FittedParam> fitted(const fx::FitContext&) const override { return {}; }
  std::string evidence(const fx::FitContext&) const override { return ""; }

 private:
  const fx::CounterModel* counter_;
  const fx::EdgeFilter* filter_;
};

/// A uniform wheel at kRpm from 7 deg; sample n counts the pulses in ((n-1) Ts, n Ts], pulse
/// kDeadMagnet left out when `dead`, modulo `wrap` when > 0. The true counts in `truth`.
an::Observations wheelLog(std::size_t n, bool dead, int wrap, std::vector<std::int64_t>& truth) {
  an::Observations o;
  o.pulsesPerRev = kP;
  o.tsSec = 0.1;
  auto lastPulse = [](std::size_t i) {
    return static_cast<std::int64_t>(std::floor((7.0 + 6.0 * kRpm * 0.1 * static_cast<double>(i)) / (360.0 / kP)));
  };
  truth.clear();
  for (std::size_t i = 1; i <= n; ++i) {
    std::int64_t c = 0;
    for (std::int64_t j = lastPulse(i - 1) + 1; j <= lastPulse(i); ++j) {
      c += dead && j % kP == kDeadMagnet ? 0 : 1;
    }
    truth.push_back(c);
    o.t.push_back(0.1 * static_cast<double>(i));
    o.counts.push_back(wrap > 0 ? c % wrap : c);
    o.refRpm.push_back(kRpm);
  }
  return o;
}

an::Evaluation fitWith(const an::Observations& o, std::unique_ptr<fx::ModelTerm> term) {
  an::Engine e(o);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  if (term) {
    terms.push_back(std::move(term));
  }
  e.setTerms(std::move(terms));
  e.fitAll();
  return e.evaluate();
}

}  // namespace

TEST(NewEffectSlots, ADecimalCounterThroughTheCounterSlot) {
  std::vector<std::int64_t> truth;
  const an::Observations o = wheelLog(300, false, 10, truth);
  const DecimalCounter counter;
  const an::Evaluation with = fitWith(o, std::make_unique<SlotTerm>(&counter, nullptr));
  EXPECT_LT(with.meanNll, 1e-3);
  EXPECT_EQ(with.predictedPulses, truth);  // every count unwrapped to what the wheel passed
  for (std::size_t i = 0; i < truth.size(); ++i) {
    ASSERT_NEAR(with.predicted[i], static_cast<double>(o.counts[i]), 1e-9) << "sample " << i;  // wrapped back
  }
  // the bare model predicts the reference's 12 to 13 pulses and cannot explain the 2s and 3s logged
  EXPECT_GT(fitWith(o, nullptr).meanNll, 1.0);
}

TEST(NewEffectSlots, AMagnetTheInputNeverSeesThroughTheEdgeFilterSlot) {
  std::vector<std::int64_t> truth;
  const an::Observations o = wheelLog(300, true, 0, truth);
  const DeadMagnet filter;
  const an::Evaluation with = fitWith(o, std::make_unique<SlotTerm>(nullptr, &filter));
  EXPECT_LT(with.meanNll, 1e-3);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    ASSERT_NEAR(with.predicted[i], static_cast<double>(truth[i]), 1e-9) << "sample " << i;
  }
  EXPECT_GT(fitWith(o, nullptr).meanNll, 0.05);  // without it: a count short every revolution
}
