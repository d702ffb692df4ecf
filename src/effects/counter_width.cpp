// counter_width: the OBC reads an n-bit free-running pulse counter that wraps; the count of a
// sample is the wrapped difference, (C_n - C_(n-1)) mod 2^bits. Analysis: the same counter as the
// engine's CounterModel (WrappingCounter, ModelSlots::counter); the width is fitted.
#include "counter_width.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

std::int64_t WrappingCounter::unwrap(std::int64_t logged, double expected) const {
  const auto mod = static_cast<double>(std::int64_t{1} << bits_);
  const auto c = static_cast<double>(logged);
  const double w = std::round((expected - c) / mod);
  return static_cast<std::int64_t>(c + std::max(0.0, w) * mod);
}

double WrappingCounter::wrap(double expected) const {
  return std::fmod(expected, static_cast<double>(std::int64_t{1} << bits_));
}

namespace {

class CounterWidth final : public Effect {
 public:
  std::string name() const override { return "counter_width"; }
  std::string summary() const override {
    return "the OBC reads an n-bit free-running counter that wraps: counts are taken modulo 2^bits";
  }
  std::string signature() const override {
    return "counts never reach 2^bits; where the expected count passes a multiple of 2^bits the logged count "
           "drops by 2^bits (a sawtooth against speed)";
  }
  std::vector<ParamSpec> params() const override {
    return {{"bits", "bit", "counter width", ParamKind::Integer, 1.0, 32.0, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return p.has("bits") ? "" : "counter_width: needs bits=N";
  }
  void simCounts(const Params& p, const SimSetup&, std::vector<std::int64_t>& counts) const override {
    const auto bits = static_cast<unsigned>(p.integer("bits", 32));
    if (bits >= 32U) {
      return;
    }
    const std::int64_t mod = std::int64_t{1} << bits;
    for (auto& c : counts) {
      c = ((c % mod) + mod) % mod;
    }
  }
  unsigned counterBits(const Params& p) const override { return static_cast<unsigned>(p.integer("bits", 32)); }
  bool singleInstance() const override { return true; }
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

/// Analysis side: counts are unwrapped against the model's prediction (ModelSlots::counter);
/// the width is chosen by likelihood among those that can hold every logged count.
class CounterWidthTerm final : public TermBase<CounterWidthTerm> {
 public:
  using TermBase::TermBase;
  std::string setFixed(const Params& p) override {
    if (p.has("bits")) {
      bits_ = static_cast<int>(p.integer("bits", 32));
      fixed_ = true;
    }
    return "";
  }
  void contribute(ModelSlots& s) override {
    counter_ = WrappingCounter(bits_);
    if (bits_ >= 1 && bits_ < 32) {
      s.counter = &counter_;  // a 32-bit counter never wraps within a sample: no counter model
    }
  }
  void fit(FitContext& ctx) override {
    std::int64_t maxCount = 0;
    for (auto c : ctx.counts()) {
      maxCount = std::max(maxCount, c);
    }
    int lo = 1;
    while (lo < 31 && (std::int64_t{1} << lo) <= maxCount) {
      ++lo;
    }
    // A width matters only where the true count reaches 2^b. With a reference speed the
    // reference bounds the true count (with a generous margin for its tracking error); without
    // one, a wrap shows only as a jump between consecutive counts of at least 2^(b-1) (the
    // wheel's pulses per sample change by far less than that in Ts). A wheel whose count is
    // wrapped by the same multiple of 2^b throughout is indistinguishable, without a reference,
    // from a slower wheel: no width is fitted then.
    const auto& c = ctx.counts();
    std::int64_t maxJump = 0;
    for (std::size_t i = 1; i < c.size(); ++i) {
      maxJump = std::max(maxJump, c[i] > c[i - 1] ? c[i] - c[i - 1] : c[i - 1] - c[i]);
    }
    double maxRefCount = 0.0;
    if (ctx.hasReference()) {
      for (double r : ctx.referenceRpm()) {
        maxRefCount = std::max(maxRefCount, std::fabs(r) / 60.0 * ctx.tsSec() * ctx.pulsesPerRev());
      }
    }
    auto canWrap = [&](int b) {
      const double mod = std::ldexp(1.0, b);
      return ctx.hasReference() ? 1.5 * maxRefCount + 2.0 >= mod : 2.0 * static_cast<double>(maxJump) >= mod;
    };
    double best = -INFINITY;
    int bestBits = 32;
    std::unique_ptr<StructureSnapshot> bestFit;
    for (int b = lo; b <= std::min(lo + 6, 30); ++b) {
      if (!canWrap(b)) {
        continue;
      }
      bits_ = b;
      // a width changes what every count means: fit it from a cold start, not from the
      // trajectory that tried to make sense of the wrapped counts
      ctx.restartStructure();
      const double ll = ctx.refitStructure();
      if (ll > best + 1e-9) {
        best = ll;
        bestBits = b;
        bestFit = ctx.saveStructure();
      }
    }
    bits_ = bestBits;
    if (bestFit) {
      ctx.restoreStructure(*bestFit);
    }
  }
  int degreesOfFreedom(int) const override { return fixed_ ? 0 : 1; }
  std::vector<FittedParam> fitted(const FitContext&) const override {
    return {{"bits", static_cast<double>(bits_), -1.0, "bit"}};
  }
  std::string evidence(const FitContext&) const override {
    std::ostringstream o;
    o << "no count reaches " << (std::int64_t{1} << std::min(bits_, 62)) << " and the counts drop by "
      << (std::int64_t{1} << std::min(bits_, 62)) << " where the wheel's pulses per sample pass it: the OBC reads a "
      << bits_ << "-bit counter that wraps";
    return o.str();
  }

 private:
  int bits_ = 32;
  WrappingCounter counter_;  // what contribute() hands the engine
};

std::unique_ptr<ModelTerm> CounterWidth::makeTerm() const { return std::make_unique<CounterWidthTerm>(*this); }

}  // namespace

const Effect& counterWidthEffect() {
  static const CounterWidth e;
  return e;
}

}  // namespace rwtacho::effects
