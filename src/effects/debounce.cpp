// debounce: the tacho input's filter ignores an edge closer than min_spacing after the last
// accepted edge. Forward model: an edge stage with that dead time (last on the line). Analysis:
// ModelSlots::debounceSec/debounceLeadSec; the dead time and the lead are fitted.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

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
  // every coarse dead time starts cold (a fixed one refines the lead from the fit it is given)
  bool fitStartsCold() const override { return !fixed_ && !tauFixed_; }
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

std::unique_ptr<ModelTerm> Debounce::makeTerm() const { return std::make_unique<DebounceTerm>(*this); }

const Effect& debounceEffect() {
  static const Debounce e;
  return e;
}

}  // namespace rwtacho::effects
