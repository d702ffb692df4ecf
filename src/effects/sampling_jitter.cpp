// sampling_jitter: each OBC sampling instant is off by a random error (Gaussian, sigma seconds),
// independently per instant. Forward model: tau_n = t_n + e_n, e_n ~ N(0, sigma^2).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

class SamplingJitter final : public Effect {
 public:
  std::string name() const override { return "sampling_jitter"; }
  std::string summary() const override { return "random error of each sampling instant (Gaussian, independent)"; }
  std::string signature() const override {
    return "random +-1 count pairs (one sample long, the next short) near sample boundaries, not locked to the "
           "revolution; more frequent at higher speed";
  }
  std::vector<ParamSpec> params() const override {
    return {{"sigma", "s", "standard deviation of each sampling instant's error", ParamKind::Real, 0.0, 1.0, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup& s) const override {
    if (!p.has("sigma")) {
      return "sampling_jitter: needs sigma=SECONDS";
    }
    if (p.real("sigma", 0.0) > s.tsSec / 4.0) {
      return "sampling_jitter: sigma must be at most Ts/4 = " + formatReal(s.tsSec / 4.0) +
             " s (instants stay ordered)";
    }
    return "";
  }
  void simSampleTimes(const Params& p, const SimSetup&, Rng& rng, std::vector<double>& t) const override {
    const double sigma = p.real("sigma", 0.0);
    for (std::size_t n = 0; n < t.size(); ++n) {
      t[n] += sigma * rng.normal();
      if (n > 0 && t[n] <= t[n - 1]) {
        t[n] = t[n - 1] + 1e-12;  // keep instants ordered (rare with sigma <= Ts/4)
      }
    }
  }
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

/// Analysis side: each boundary's angle is spread by sigma * speed (ModelSlots::coherentJitterSec);
/// sigma is fitted by maximum likelihood.
class SamplingJitterTerm final : public JitterTerm<SamplingJitterTerm> {
 public:
  using JitterTerm::JitterTerm;
  static constexpr bool kSearchAboveTwoSpacings = true;  // a time error of the instants: any size (JitterTerm)
  void contribute(ModelSlots& s) override { s.coherentJitterSec += sigma_; }
  std::string evidence(const FitContext& ctx) const override {
    std::ostringstream o;
    o.precision(3);
    o << "counts flip by +-1 in pairs (one sample long, the next short) at random, not tied to the wheel "
         "phase: each sampling instant is off by sigma = "
      << sigma_ << " s (" << fitted(ctx)[1].value << " deg of wheel rotation)";
    return o.str();
  }
};

std::unique_ptr<ModelTerm> SamplingJitter::makeTerm() const { return std::make_unique<SamplingJitterTerm>(*this); }

}  // namespace

const Effect& samplingJitterEffect() {
  static const SamplingJitter e;
  return e;
}

}  // namespace rwtacho::effects
