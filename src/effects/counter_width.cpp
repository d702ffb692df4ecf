// counter_width: the OBC reads an n-bit free-running pulse counter that wraps; the count of a
// sample is the wrapped difference, (C_n - C_(n-1)) mod 2^bits.
#include "effect_common.hpp"

namespace rwtacho::effects {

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
};

}  // namespace

const Effect& counterWidthEffect() {
  static const CounterWidth e;
  return e;
}

}  // namespace rwtacho::effects
