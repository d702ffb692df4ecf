// missed_pulses: each tacho pulse is lost with probability p (a weak signal, a threshold).
// Forward model: an edge stage that drops each edge with probability p (after spurious pulses
// are added, at the receiver). Analysis: a slip channel, delta ~ Binomial(true pulses, p).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

class MissedStage final : public EdgeStage {
 public:
  MissedStage(EdgeSink* next, double p, Rng* rng) : EdgeStage(next), p_(p), rng_(rng) {}
  void accept(const Edge& e) override {
    if (!rng_->bernoulli(p_)) {
      next_->accept(e);
    }
  }

 private:
  double p_;
  Rng* rng_;
};

class MissedPulses final : public Effect {
 public:
  std::string name() const override { return "missed_pulses"; }
  std::string summary() const override { return "each tacho pulse lost with probability p (weak signal, threshold)"; }
  std::string signature() const override {
    return "counts below the model's prediction by 1 at random samples, not locked to the revolution; the mean "
           "count is low by a fraction p";
  }
  std::vector<ParamSpec> params() const override {
    return {{"p", "-", "probability that a pulse is lost", ParamKind::Real, 0.0, 1.0, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return p.has("p") ? "" : "missed_pulses: needs p=PROBABILITY";
  }
  std::unique_ptr<EdgeStage> makeEdgeStage(const Params& p, const SimSetup&, Rng* rng, EdgeSink* next) const override {
    return std::make_unique<MissedStage>(next, p.real("p", 0.0), rng);
  }
  bool actsOnEdges() const override { return true; }
  int edgeStageOrder() const override { return 30; }
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

/// missed_pulses: delta = pulses lost ~ Binomial(true pulses, p).
class MissChannel final : public SlipChannel {
 public:
  double p = 1e-3;  // a small loss probability until fitted: a lost pulse is then cheap enough
                    // for the first path to take it as a loss rather than as a phase error
  void deltaPmf(std::int64_t m, double, int h, double* pmf) const override {
    if (p <= 0.0 || m <= 0) {
      pmf[h] = 1.0;
      return;
    }
    // logBinomial(m, d, p) with the parts that do not depend on d once: the same operands in the
    // same order, so the same values. Past the mode (m + 1) p the pmf falls, so from the first
    // term there below kExpUnderflows on every exp() is +0: written as 0 without evaluating it
    const double lgm = logFactorial(m);
    const double lp = std::log(p);
    const double lq = std::log1p(-p);
    const double mode = static_cast<double>(m + 1) * p;
    const int last = static_cast<int>(std::min<std::int64_t>(h, m));
    writeFallingPmf(
        last, mode,
        [&](int d) {
          return lgm - logFactorial(d) - logFactorial(m - d) + static_cast<double>(d) * lp +
                 static_cast<double>(m - d) * lq;
        },
        pmf + h, 1);
  }
  double deltaSpread(std::int64_t m, double) const override {
    const double mm = static_cast<double>(std::max<std::int64_t>(m, 0));
    return mm * p + std::sqrt(mm * p * (1.0 - p));
  }
};

class MissedPulsesTerm final : public TermBase<MissedPulsesTerm> {
 public:
  using TermBase::TermBase;
  std::string setFixed(const Params& prm) override {
    if (prm.has("p")) {
      ch_.p = prm.real("p", 0.0);
      fixed_ = true;
    }
    return "";
  }
  void contribute(ModelSlots& s) override { s.slips.push_back(&ch_); }
  void fit(FitContext& ctx) override {
    std::int64_t lost = 0;
    std::int64_t extra = 0;
    ctx.slipCounts(lost, extra);
    const double pulses = std::max(ctx.truePulses(), 1.0);
    // up to 1 pulse in 4 lost: beyond that the tacho signal is not a tacho signal any more,
    // and the count model's window would grow with the losses
    const double p0 = std::clamp(static_cast<double>(lost) / pulses, 1e-6, 0.25);
    ch_.p = fitScalarLog(
        ctx, [this](double x) { ch_.p = x; }, std::max(1e-7, p0 / 30.0), std::min(0.25, p0 * 30.0), err_);
  }
  int degreesOfFreedom(int) const override { return fixed_ ? 0 : 1; }
  std::vector<FittedParam> fitted(const FitContext&) const override { return {{"p", ch_.p, err_, "-"}}; }
  std::string evidence(const FitContext& ctx) const override {
    std::int64_t lost = 0;
    std::int64_t extra = 0;
    ctx.slipCounts(lost, extra);
    std::ostringstream o;
    o.precision(3);
    o << "some samples count one pulse less than the wheel turned, at random (" << lost
      << " pulses lost on the most likely path, not tied to the wheel phase): each pulse is lost with "
         "probability p = "
      << ch_.p;
    return o.str();
  }

 private:
  MissChannel ch_;
  double err_ = -1.0;
};

}  // namespace

std::unique_ptr<ModelTerm> MissedPulses::makeTerm() const { return std::make_unique<MissedPulsesTerm>(*this); }

const Effect& missedPulsesEffect() {
  static const MissedPulses e;
  return e;
}

}  // namespace rwtacho::effects
