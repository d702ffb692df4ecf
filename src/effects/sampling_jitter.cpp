// sampling_jitter: each OBC sampling instant is off by a random error (Gaussian, sigma seconds),
// independently per instant. Forward model: tau_n = t_n + e_n, e_n ~ N(0, sigma^2).
#include "effect_common.hpp"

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
      return "sampling_jitter: sigma must be at most Ts/4 = " + formatReal(s.tsSec / 4.0) + " s (instants stay ordered)";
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
};

class ClockDrift final : public Effect {
 public:
  std::string name() const override { return "clock_drift"; }
  std::string summary() const override {
    return "OBC sampling clock off by a fixed rate: the true period is Ts*(1 + ppm*1e-6); the log keeps nominal times";
  }
  std::string signature() const override {
    return "with a reference speed: the mean count is biased by ppm*1e-6 of the expected count and the wheel "
           "phase drifts linearly; without one it is indistinguishable from a speed offset";
  }
  std::vector<ParamSpec> params() const override {
    return {{"ppm", "ppm", "sampling period error, parts per million (positive: longer true periods)",
             ParamKind::Real, -1e5, 1e5, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return p.has("ppm") ? "" : "clock_drift: needs ppm=PPM";
  }
  void simSampleTimes(const Params& p, const SimSetup&, Rng&, std::vector<double>& t) const override {
    const double scale = 1.0 + p.real("ppm", 0.0) * 1e-6;
    for (double& x : t) {
      x *= scale;
    }
  }
};

}  // namespace

const Effect& samplingJitterEffect() {
  static const SamplingJitter e;
  return e;
}
const Effect& clockDriftEffect() {
  static const ClockDrift e;
  return e;
}

}  // namespace rwtacho::effects
