// A term already fitted to a log (ModelTerm::setWarm, set by the diagnosis on the effects it
// accepted) refines its values instead of searching again from cold starts (issue 13): fewer
// structure restarts and refits, and never a worse fit than it started from.
#include <cmath>
#include <gtest/gtest.h>
#include <memory>
#include <string>
#include <vector>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"
#include "simulated_log.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;
namespace sim = rwtacho::sim;

namespace {

/// The engine as a term sees it, counting the structure fits the term asks for.
class CountingContext final : public fx::FitContext {
 public:
  explicit CountingContext(an::Engine& e) : e_(e) {}
  int restarts = 0;
  int refits = 0;
  int pulsesPerRev() const override { return e_.pulsesPerRev(); }
  double tsSec() const override { return e_.tsSec(); }
  bool hasReference() const override { return e_.hasReference(); }
  std::size_t samples() const override { return e_.samples(); }
  const std::vector<std::int64_t>& counts() const override { return e_.counts(); }
  const std::vector<double>& referenceRpm() const override { return e_.referenceRpm(); }
  double logLikelihood() override { return e_.logLikelihood(); }
  double refitStructure() override {
    ++refits;
    return e_.refitStructure();
  }
  double refitStructureQuick(int iterations) override {
    ++refits;
    return e_.refitStructureQuick(iterations);
  }
  void restartStructure() override {
    ++restarts;
    e_.restartStructure();
  }
  std::unique_ptr<fx::StructureSnapshot> saveStructure() const override { return e_.saveStructure(); }
  void restoreStructure(const fx::StructureSnapshot& s) override { e_.restoreStructure(s); }
  const std::vector<double>& trajectory() const override { return e_.trajectory(); }
  const std::vector<double>& speed() const override { return e_.speed(); }
  const std::vector<double>& offsets() const override { return e_.offsets(); }
  const std::vector<double>& offsetErrors() const override { return e_.offsetErrors(); }
  const std::vector<double>& bracketResiduals() const override { return e_.bracketResiduals(); }
  void slipCounts(std::int64_t& lost, std::int64_t& extra) const override { e_.slipCounts(lost, extra); }
  double truePulses() const override { return e_.truePulses(); }

 private:
  an::Engine& e_;
};

struct Case {
  const char* simulated;
  const char* fitted;
};

}  // namespace

// For each effect whose full fit restarts the structure or scans its options: fitted once, then
// fitted again warm on the same log, it asks for no restart and fewer refits than a second full
// fit, and ends at least as likely as where it began (to the structure fit's tolerance); a copy marked warm for another
// log's length (the whole log's fit on a block of it) searches in full.
TEST(WarmTerms, RefineWithoutColdStartsAndNeverWorse) {
  const std::vector<Case> cases = {{"sampling_jitter:sigma=0.002", "sampling_jitter"},
                                   {"clock_drift:ppm=800", "clock_drift"},
                                   {"speed_ripple:k=2,fraction=0.01", "speed_ripple"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.simulated);
    const an::Observations obs = an::testing::simulatedLog(18, 0.1, 1234.0, 600, {c.simulated}, true, 5);
    auto fitted = [&] {
      auto e = std::make_unique<an::Engine>(obs);
      std::vector<std::unique_ptr<fx::ModelTerm>> terms;
      terms.push_back(an::makeTerm(c.fitted));
      e->setTerms(std::move(terms));
      e->fitAll();
      return e;
    };
    auto cold = fitted();
    CountingContext full(*cold);
    cold->terms().front()->fit(full);  // not warm: the full search again
    EXPECT_GT(full.restarts + full.refits, 2);

    auto e = fitted();
    const double before = e->logLikelihood();
    fx::ModelTerm& w = *e->terms().front();
    w.setWarm(obs.size());
    CountingContext warm(*e);
    w.fit(warm);
    EXPECT_EQ(warm.restarts, 0);
    EXPECT_LT(warm.refits, full.refits);
    const double after = e->logLikelihood();
    // within the structure fit's own convergence tolerance (1e-6 nats per sample, engine.cpp)
    EXPECT_GE(after, before - 1e-6 * static_cast<double>(obs.size())) << after - before;

    w.setWarm(obs.size() + 1);  // warm for another log's length: not here
    CountingContext other(*e);
    w.fit(other);
    EXPECT_EQ(other.restarts, full.restarts);
    EXPECT_EQ(other.refits, full.refits);
  }
}
