// chattering_magnet: one magnet of the P (a cracked or loose one) sometimes makes its edge twice,
// both inside the same sample, so the count is one high exactly where that pulse passes. Written
// in docs/tutorial-pulse-effect.md as the example of an effect tied to one pulse index; copy it to
// src/effects/ and add one line to src/effects/registry.cpp to make it part of the library.
//
// Forward model (simulator): an edge stage that repeats each edge of pulse `pulse` with
// probability q, a microsecond later.
// Model term (analysis): a slip channel of scope Pulse: in a sample where pulse k passes m_k
// times, the extra counts are Binomial(m_k, q). The engine tells the channel which pulses pass
// (SlipSample::firstPulse, truePulses); the term picks k by likelihood and fits q.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

constexpr double kRepeatDelaySec = 1e-6;  // the second edge of a chattering magnet, after the first
constexpr double kMaxQ = 0.5;             // beyond one extra edge in two passes: not a chattering magnet

std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0 && (a < 0) != (b < 0)) ? 1 : 0); }

/// Passes of pulse k (mod P) among pulses first .. first + m - 1.
std::int64_t passesOf(std::int64_t k, std::int64_t first, std::int64_t m, int p) {
  return floorDiv(first + m - 1 - k, p) - floorDiv(first - 1 - k, p);
}

/// pmf[h - x] += w * P(x extra counts | `passes` passes, each doubled with probability q).
void addExtra(std::int64_t passes, double q, double w, int h, double* pmf) {
  for (std::int64_t x = 0; x <= passes && x <= h; ++x) {
    const double lb = std::lgamma(passes + 1.0) - std::lgamma(x + 1.0) - std::lgamma(passes - x + 1.0);
    pmf[h - x] +=
        w * std::exp(lb + static_cast<double>(x) * std::log(q) + static_cast<double>(passes - x) * std::log1p(-q));
  }
}

class MarkChannel final : public SlipChannel {
 public:
  int pulse = 0;
  double q = 1e-3;
  SlipScope scope() const override { return SlipScope::Pulse; }
  void deltaPmfAt(const SlipSample& s, int h, double* pmf) const override {
    addExtra(passesOf(pulse, s.firstPulse, std::max<std::int64_t>(s.truePulses, 0), s.pulsesPerRev), q, 1.0, h, pmf);
  }
  // Averaged over where the pulses fall: m pulses pass pulse k floor(m/P) or ceil(m/P) times.
  void deltaPmf(std::int64_t m, double, int h, double* pmf) const override {
    const int p = std::max(pulsesPerRev, 1);
    const std::int64_t lo = std::max<std::int64_t>(m, 0) / p;
    const double frac = static_cast<double>(std::max<std::int64_t>(m, 0) % p) / p;
    addExtra(lo, q, 1.0 - frac, h, pmf);
    if (frac > 0.0) {
      addExtra(lo + 1, q, frac, h, pmf);
    }
  }
  double deltaSpread(std::int64_t m, double) const override {
    const double passes = std::ceil(static_cast<double>(std::max<std::int64_t>(m, 0)) / std::max(pulsesPerRev, 1));
    return passes * q + std::sqrt(passes * q * (1.0 - q));
  }
  int pulsesPerRev = 1;
};

class ChatteringMagnetTerm final : public TermBase<ChatteringMagnetTerm> {
 public:
  using TermBase::TermBase;
  std::string setFixed(const Params& p) override {
    if (p.has("pulse")) {
      ch_.pulse = static_cast<int>(p.integer("pulse", 0));
      pulseFixed_ = true;
    }
    if (p.has("q")) {
      ch_.q = p.real("q", 0.0);
      fixed_ = pulseFixed_;
      qFixed_ = true;
    }
    return "";
  }
  void contribute(ModelSlots& s) override {
    ch_.pulsesPerRev = std::max(s.pulsesPerRev, 1);
    s.slips.push_back(&ch_);
  }
  void fit(FitContext& ctx) override {
    const int p = ctx.pulsesPerRev();
    std::int64_t lost = 0;
    std::int64_t extra = 0;
    ctx.slipCounts(lost, extra);
    // a first q: the extra counts on the most likely path over the passes of one pulse
    const double passes = std::max(ctx.truePulses() / p, 1.0);
    const double q0 = std::clamp(static_cast<double>(extra) / passes, 1e-4, kMaxQ);
    if (!qFixed_) {
      ch_.q = q0;
    }
    if (!pulseFixed_) {
      // which pulse: the one whose doubling explains the counts best
      ch_.pulse = 0;
      double bestLl = -INFINITY;
      int best = 0;
      for (int k = 0; k < p; ++k) {
        ch_.pulse = k;
        const double ll = ctx.logLikelihood();
        if (ll > bestLl) {
          bestLl = ll;
          best = k;
        }
      }
      ch_.pulse = best;
      ctx.refitStructure();
    }
    if (!qFixed_) {
      ch_.q = fitScalarLog(
          ctx, [this](double x) { ch_.q = x; }, std::max(1e-5, q0 / 30.0), std::min(kMaxQ, q0 * 30.0), err_);
    }
  }
  int degreesOfFreedom(int) const override { return (pulseFixed_ ? 0 : 1) + (qFixed_ ? 0 : 1); }
  std::vector<FittedParam> fitted(const FitContext&) const override {
    return {{"pulse", static_cast<double>(ch_.pulse), -1.0, "-"}, {"q", ch_.q, err_, "-"}};
  }
  std::string evidence(const FitContext& ctx) const override {
    std::int64_t lost = 0;
    std::int64_t extra = 0;
    ctx.slipCounts(lost, extra);
    std::ostringstream o;
    o.precision(3);
    o << "the extra counts come where pulse " << ch_.pulse << " passes (" << extra
      << " on the most likely path): its magnet makes a second edge with probability q = " << ch_.q;
    return o.str();
  }

 private:
  MarkChannel ch_;
  double err_ = -1.0;
  bool pulseFixed_ = false;
  bool qFixed_ = false;
};

class RepeatStage final : public EdgeStage {
 public:
  RepeatStage(EdgeSink* next, int pulse, double q, Rng* rng) : EdgeStage(next), pulse_(pulse), q_(q), rng_(rng) {}
  double lookaheadSec() const override { return kRepeatDelaySec; }
  void accept(const Edge& e) override {
    next_->accept(e);
    if (e.pulse == pulse_ && rng_->bernoulli(q_)) {
      next_->accept(Edge{e.tSec + kRepeatDelaySec, e.pulse});
    }
  }

 private:
  int pulse_;
  double q_;
  Rng* rng_;
};

class ChatteringMagnet final : public Effect {
 public:
  std::string name() const override { return "chattering_magnet"; }
  std::string summary() const override {
    return "one magnet (pulse) sometimes makes its edge twice: a cracked or loose magnet, a chattering pickup";
  }
  std::string signature() const override {
    return "counts one high at random samples, but only in samples where one pulse passes: tied to the wheel phase";
  }
  std::vector<ParamSpec> params() const override {
    return {{"pulse", "-", "which pulse chatters (0..P-1)", ParamKind::Integer, 0.0, 1023.0, ""},
            {"q", "-", "probability that its edge is made twice", ParamKind::Real, 0.0, 1.0, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup& setup) const override {
    if (!p.has("pulse") || !p.has("q")) {
      return "chattering_magnet: needs pulse=INDEX and q=PROBABILITY";
    }
    return p.integer("pulse", 0) < setup.pulsesPerRev ? "" : "chattering_magnet: pulse must be below P";
  }
  std::unique_ptr<EdgeStage> makeEdgeStage(const Params& p, const SimSetup&, Rng* rng, EdgeSink* next) const override {
    return std::make_unique<RepeatStage>(next, static_cast<int>(p.integer("pulse", 0)), p.real("q", 0.0), rng);
  }
  bool actsOnEdges() const override { return true; }
  int edgeStageOrder() const override { return 25; }  // on the line, after noise, before the receiver
  std::unique_ptr<ModelTerm> makeTerm() const override { return std::make_unique<ChatteringMagnetTerm>(*this); }
};

}  // namespace

const Effect& chatteringMagnetEffect() {
  static const ChatteringMagnet e;
  return e;
}

}  // namespace rwtacho::effects
