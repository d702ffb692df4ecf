// Effects on the stream of tacho edges: missed_pulses, spurious_pulses, edge_jitter, debounce.
// Each is a streaming EdgeStage (effect.hpp), applied in physical order on the line:
// edge_jitter (10) -> spurious_pulses (20) -> missed_pulses (30) -> debounce (40).
#include <algorithm>
#include <cmath>
#include <queue>

#include "effect_common.hpp"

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
};

}  // namespace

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
