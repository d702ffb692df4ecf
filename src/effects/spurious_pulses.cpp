// spurious_pulses: extra pulses from noise on the tacho line, a Poisson process of a given rate.
// Forward model: an edge stage that inserts edges (pulse -1) at exponential intervals. Analysis: a
// slip channel, delta ~ -Poisson(rate Ts).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

class SpuriousStage final : public EdgeStage {
 public:
  SpuriousStage(EdgeSink* next, double rate, Rng* rng) : EdgeStage(next), rate_(rate), rng_(rng) {
    nextT_ = rate_ > 0.0 ? rng_->exponential(1.0 / rate_) : INFINITY;
  }
  void accept(const Edge& e) override {
    emitBefore(e.tSec);
    next_->accept(e);
  }
  void flushUntil(double t) override {
    emitBefore(t);
    next_->flushUntil(t);
  }

 private:
  void emitBefore(double t) {
    while (nextT_ < t) {
      next_->accept(Edge{nextT_, -1});
      nextT_ += rng_->exponential(1.0 / rate_);
    }
  }
  double rate_;
  Rng* rng_;
  double nextT_;
};

class SpuriousPulses final : public Effect {
 public:
  std::string name() const override { return "spurious_pulses"; }
  std::string summary() const override {
    return "extra pulses from noise on the tacho line, a Poisson process of the given rate";
  }
  std::string signature() const override {
    return "counts above the prediction by 1 at random samples, at a rate independent of the speed";
  }
  std::vector<ParamSpec> params() const override {
    return {{"rate", "1/s", "mean number of extra pulses per second", ParamKind::Real, 0.0, 1e7, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return p.has("rate") ? "" : "spurious_pulses: needs rate=PER_SECOND";
  }
  std::unique_ptr<EdgeStage> makeEdgeStage(const Params& p, const SimSetup&, Rng* rng, EdgeSink* next) const override {
    return std::make_unique<SpuriousStage>(next, p.real("rate", 0.0), rng);
  }
  bool actsOnEdges() const override { return true; }
  int edgeStageOrder() const override { return 20; }
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

/// spurious_pulses: delta = -(extra pulses) ~ -Poisson(rate * Ts).
class SpuriousChannel final : public SlipChannel {
 public:
  double rate = 1e-3;  // per second, until fitted (see MissChannel)
  void deltaPmf(std::int64_t, double ts, int h, double* pmf) const override {
    const double mu = rate * ts;
    if (mu <= 0.0) {
      pmf[h] = 1.0;
      return;
    }
    // the Poisson's log-pmf with log(mu) once and ln k! from logFactorial() (the same values);
    // past the mode mu the pmf falls, so from the first term there below kExpUnderflows on every
    // exp() is +0: written as 0 without evaluating it
    const double lmu = std::log(mu);
    writeFallingPmf(
        h, mu, [&](int k) { return -mu + k * lmu - logFactorial(k); }, pmf + h, -1);
  }
  double deltaSpread(std::int64_t, double ts) const override { return rate * ts + std::sqrt(rate * ts); }
  bool dependsOnCount() const override { return false; }  // -Poisson(rate Ts) whatever passed
};

class SpuriousPulsesTerm final : public TermBase<SpuriousPulsesTerm> {
 public:
  using TermBase::TermBase;
  std::string setFixed(const Params& prm) override {
    if (prm.has("rate")) {
      ch_.rate = prm.real("rate", 0.0);
      fixed_ = true;
    }
    return "";
  }
  void contribute(ModelSlots& s) override { s.slips.push_back(&ch_); }
  void fit(FitContext& ctx) override {
    std::int64_t lost = 0;
    std::int64_t extra = 0;
    ctx.slipCounts(lost, extra);
    const double duration = static_cast<double>(ctx.samples()) * ctx.tsSec();
    const double r0 = std::max(static_cast<double>(extra), 0.5) / duration;
    const double rMax = 2.0 / ctx.tsSec();  // at most two extra pulses per sample on average
    ch_.rate = fitScalarLog(
        ctx, [this](double x) { ch_.rate = x; }, std::min(r0 / 30.0, 0.5 * rMax), std::min(r0 * 30.0, rMax), err_);
  }
  int degreesOfFreedom(int) const override { return fixed_ ? 0 : 1; }
  std::vector<FittedParam> fitted(const FitContext&) const override { return {{"rate", ch_.rate, err_, "1/s"}}; }
  std::string evidence(const FitContext& ctx) const override {
    std::int64_t lost = 0;
    std::int64_t extra = 0;
    ctx.slipCounts(lost, extra);
    std::ostringstream o;
    o.precision(3);
    o << "some samples count one pulse more than the wheel turned, at random (" << extra
      << " extra pulses on the most likely path): noise on the tacho line adds pulses at " << ch_.rate << " per second";
    return o.str();
  }

 private:
  SpuriousChannel ch_;
  double err_ = -1.0;
};

}  // namespace

std::unique_ptr<ModelTerm> SpuriousPulses::makeTerm() const { return std::make_unique<SpuriousPulsesTerm>(*this); }

const Effect& spuriousPulsesEffect() {
  static const SpuriousPulses e;
  return e;
}

}  // namespace rwtacho::effects
