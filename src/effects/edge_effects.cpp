// Effects on the stream of tacho edges: missed_pulses, spurious_pulses, edge_jitter, debounce.
// Each is a streaming EdgeStage (effect.hpp), applied in physical order on the line:
// edge_jitter (10) -> spurious_pulses (20) -> missed_pulses (30) -> debounce (40).
#include <algorithm>
#include <cmath>
#include <math.h>  // lgamma_r
#include <queue>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

// ---------------------------------------------------------------- missed_pulses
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

// ---------------------------------------------------------------- spurious_pulses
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

// ---------------------------------------------------------------- edge_jitter
class JitterStage final : public EdgeStage {
 public:
  JitterStage(EdgeSink* next, double sigma, Rng* rng) : EdgeStage(next), sigma_(sigma), rng_(rng) {}
  double lookaheadSec() const override { return kClip * sigma_; }
  void accept(const Edge& e) override {
    const double z = std::clamp(rng_->normal(), -kClip, kClip);
    heap_.push(Edge{e.tSec + sigma_ * z, e.pulse});
    release(e.tSec - kClip * sigma_);
  }
  void flushUntil(double t) override {
    release(t - kClip * sigma_);
    next_->flushUntil(t - kClip * sigma_);
  }

 private:
  static constexpr double kClip = 8.0;  // jitter is clipped at 8 sigma so the stream can be released in order
  struct Later {
    bool operator()(const Edge& a, const Edge& b) const { return a.tSec > b.tSec; }
  };
  void release(double upTo) {
    while (!heap_.empty() && heap_.top().tSec < upTo) {
      next_->accept(heap_.top());
      heap_.pop();
    }
  }
  double sigma_;
  Rng* rng_;
  std::priority_queue<Edge, std::vector<Edge>, Later> heap_;
};

class EdgeJitter final : public Effect {
 public:
  std::string name() const override { return "edge_jitter"; }
  std::string summary() const override {
    return "random timing noise on each tacho edge (Gaussian, independent per edge, clipped at 8 sigma)";
  }
  std::string signature() const override {
    return "random +-1 count pairs near sample boundaries like sampling_jitter, but each edge independently; "
           "distinguishable from it only when sigma times the pulse rate approaches one";
  }
  std::vector<ParamSpec> params() const override {
    return {{"sigma", "s", "standard deviation of each edge's timing error", ParamKind::Real, 0.0, 1.0, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return p.has("sigma") ? "" : "edge_jitter: needs sigma=SECONDS";
  }
  std::unique_ptr<EdgeStage> makeEdgeStage(const Params& p, const SimSetup&, Rng* rng, EdgeSink* next) const override {
    return std::make_unique<JitterStage>(next, p.real("sigma", 0.0), rng);
  }
  bool actsOnEdges() const override { return true; }
  int edgeStageOrder() const override { return 10; }
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

// ---------------------------------------------------------------- debounce
class DebounceStage final : public EdgeStage {
 public:
  DebounceStage(EdgeSink* next, double minSpacing) : EdgeStage(next), tau_(minSpacing) {}
  void accept(const Edge& e) override {
    if (e.tSec - last_ >= tau_) {
      last_ = e.tSec;
      next_->accept(e);
    }
  }

 private:
  double tau_;
  double last_ = -INFINITY;
};

class Debounce final : public Effect {
 public:
  std::string name() const override { return "debounce"; }
  std::string summary() const override {
    return "the tacho input's debounce filter: an edge closer than min_spacing after the last accepted edge is "
           "merged into it (ignored)";
  }
  std::string signature() const override {
    return "counts saturate near Ts/min_spacing at high speed (the pulse spacing in time falls below "
           "min_spacing); with misplaced pulses, the closest pairs are lost first";
  }
  std::vector<ParamSpec> params() const override {
    return {{"min_spacing", "s", "shortest accepted time between edges", ParamKind::Real, 0.0, 1.0, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return p.has("min_spacing") ? "" : "debounce: needs min_spacing=SECONDS";
  }
  std::unique_ptr<EdgeStage> makeEdgeStage(const Params& p, const SimSetup&, Rng*, EdgeSink* next) const override {
    return std::make_unique<DebounceStage>(next, p.real("min_spacing", 0.0));
  }
  bool actsOnEdges() const override { return true; }
  int edgeStageOrder() const override { return 40; }
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

// ================================================================ analysis side

// ln Gamma(x) for x > 0. Not lgamma: it writes the global signgam, a data race when the
// diagnosis fits candidates on several threads (found by ThreadSanitizer in
// Analyze.ResultDoesNotDependOnTheNumberOfThreads); lgamma_r returns the sign instead.
double logGamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

double logBinomial(std::int64_t n, std::int64_t k, double p) {
  return logGamma(static_cast<double>(n) + 1.0) - logGamma(static_cast<double>(k) + 1.0) -
         logGamma(static_cast<double>(n - k) + 1.0) + static_cast<double>(k) * std::log(p) +
         static_cast<double>(n - k) * std::log1p(-p);
}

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
    for (int d = 0; d <= h && d <= m; ++d) {
      pmf[h + d] = std::exp(logBinomial(m, d, p));
    }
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
    for (int k = 0; k <= h; ++k) {
      pmf[h - k] = std::exp(-mu + k * std::log(mu) - logGamma(k + 1.0));
    }
  }
  double deltaSpread(std::int64_t, double ts) const override { return rate * ts + std::sqrt(rate * ts); }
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

class EdgeJitterTerm final : public JitterTerm<EdgeJitterTerm> {
 public:
  using JitterTerm::JitterTerm;
  void contribute(ModelSlots& s) override { s.edgeJitterSec += sigma_; }
  std::string evidence(const FitContext& ctx) const override {
    std::ostringstream o;
    o.precision(3);
    o << "pulses near a sample boundary land on either side at random: each edge's time is off by sigma = " << sigma_
      << " s (" << fitted(ctx)[1].value
      << " deg of rotation); when sigma times the pulse rate is well below one this looks the same as "
         "sampling_jitter";
    return o.str();
  }
};

class DebounceTerm final : public TermBase<DebounceTerm> {
 public:
  using TermBase::TermBase;
  std::string setFixed(const Params& p) override {
    if (p.has("min_spacing")) {
      tau_ = p.real("min_spacing", 0.0);
      tauFixed_ = true;  // the lead (which pulses the filter keeps) is still fitted
    }
    return "";
  }
  void contribute(ModelSlots& s) override {
    s.debounceSec = std::max(s.debounceSec, tau_);
    s.debounceLeadSec = lead_;
  }
  void fit(FitContext& ctx) override {
    const double v = maxSpeed(ctx);
    if (v <= 0.0) {
      tau_ = 0.0;
      return;
    }
    if (tauFixed_) {
      fitLead(ctx);
      return;
    }
    const double spacing = 1.0 / v;  // shortest time between nominal pulses
    // A dead time shorter than half the nominal spacing merges nothing (a pulse would have to
    // be misplaced by more than half a spacing, beyond the paper's precondition theta_e <=
    // 180/P), so the coarse grid starts there: 0.5 to 6 spacings, 5 values.
    // A dead time changes which pulses are counted at all: each coarse value is fitted from a
    // cold start (the current trajectory made sense of the merged counts some other way); the
    // time since the last edge accepted before the log (which of every other pulse, every
    // third, ... the filter keeps) is then chosen warm, at the best dead time, among three leads.
    double bestLl = -INFINITY;
    double best = spacing;
    std::unique_ptr<StructureSnapshot> bestFit;
    for (int i = 0; i < 5; ++i) {
      const double tau = 0.5 * spacing * std::pow(12.0, i / 4.0);
      tau_ = tau;
      lead_ = 0.5 * tau;
      ctx.restartStructure();
      const double ll = ctx.refitStructureQuick(4);
      if (ll > bestLl) {
        bestLl = ll;
        best = tau;
        bestFit = ctx.saveStructure();
      }
    }
    tau_ = best;
    lead_ = 0.5 * best;
    ctx.restoreStructure(*bestFit);
    ctx.refitStructure();
    fitLead(ctx);
    tau_ = fitScalarLog(
        ctx, [this](double x) { tau_ = x; }, best / 1.6, best * 1.6, err_, 6, 10);
  }
  int degreesOfFreedom(int) const override { return fixed_ || tauFixed_ ? 0 : 1; }
  std::vector<FittedParam> fitted(const FitContext&) const override {
    return {{"min_spacing", tau_, err_, "s"}, {"lead", lead_, -1.0, "s"}};
  }
  std::string evidence(const FitContext& ctx) const override {
    std::ostringstream o;
    o.precision(3);
    o << "the counts fall short of the pulses the wheel passes where pulses come closer than " << tau_
      << " s (saturation near Ts/min_spacing = " << ctx.tsSec() / std::max(tau_, 1e-12)
      << " per sample): the input's debounce filter merges them";
    return o.str();
  }

 private:
  /// The time since the last edge accepted before the log, among three fractions of the dead
  /// time, each from a cold start (it decides which pulses are counted); the best fit is kept.
  void fitLead(FitContext& ctx) {
    double bestLl = ctx.refitStructure();
    double bestLead = lead_;
    std::unique_ptr<StructureSnapshot> bestFit = ctx.saveStructure();
    for (int j = 0; j < 3; ++j) {
      lead_ = tau_ * (0.1 + 0.4 * j);
      ctx.restartStructure();
      const double ll = ctx.refitStructure();
      if (ll > bestLl) {
        bestLl = ll;
        bestLead = lead_;
        bestFit = ctx.saveStructure();
      }
    }
    lead_ = bestLead;
    ctx.restoreStructure(*bestFit);
  }

  double tau_ = 0.0;
  double lead_ = 0.0;
  double err_ = -1.0;
  bool tauFixed_ = false;
};

}  // namespace

std::unique_ptr<ModelTerm> MissedPulses::makeTerm() const { return std::make_unique<MissedPulsesTerm>(*this); }
std::unique_ptr<ModelTerm> SpuriousPulses::makeTerm() const { return std::make_unique<SpuriousPulsesTerm>(*this); }
std::unique_ptr<ModelTerm> EdgeJitter::makeTerm() const { return std::make_unique<EdgeJitterTerm>(*this); }
std::unique_ptr<ModelTerm> Debounce::makeTerm() const { return std::make_unique<DebounceTerm>(*this); }

namespace {}  // namespace

const Effect& missedPulsesEffect() {
  static const MissedPulses e;
  return e;
}
const Effect& spuriousPulsesEffect() {
  static const SpuriousPulses e;
  return e;
}
const Effect& edgeJitterEffect() {
  static const EdgeJitter e;
  return e;
}
const Effect& debounceEffect() {
  static const Debounce e;
  return e;
}

}  // namespace rwtacho::effects
