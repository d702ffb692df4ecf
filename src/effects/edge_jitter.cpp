// edge_jitter: random timing noise on each tacho edge (Gaussian, independent per edge, clipped
// at 8 sigma). Forward model: an edge stage that moves each edge and re-orders the stream.
// Analysis: each pulse is spread independently (ModelSlots::edgeJitterSec); sigma fitted.
#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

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

class EdgeJitterTerm final : public JitterTerm<EdgeJitterTerm> {
 public:
  using JitterTerm::JitterTerm;
  // Not above two spacings: the row costs in proportion to the spread, and a spread of several
  // spacings spreads a count normally as a sampling jitter does (the same likelihood to 1e-5
  // nats/sample on issue 13's P 36, 6000 rpm log), whose fit goes on up to Ts / 4 (JitterTerm)
  static constexpr bool kSearchAboveTwoSpacings = false;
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

}  // namespace

std::unique_ptr<ModelTerm> EdgeJitter::makeTerm() const { return std::make_unique<EdgeJitterTerm>(*this); }

const Effect& edgeJitterEffect() {
  static const EdgeJitter e;
  return e;
}

}  // namespace rwtacho::effects
