// nonuniformity: each tacho pulse misplaced by a fixed offset d_k, |d_k| <= theta_e (the paper's
// effect, section 2.2). Forward model: pulse k sits at k*360/P + d_k.
#include <cmath>

#include "effect_common.hpp"

namespace rwtacho::effects {

namespace {

class Nonuniformity final : public Effect {
 public:
  std::string name() const override { return "nonuniformity"; }
  std::string summary() const override {
    return "tacho pulses misplaced by fixed offsets d_k, |d_k| <= theta_e (machining errors; Son 2021 section 2.2)";
  }
  std::string signature() const override {
    return "a count pattern locked to the revolution: N-1/N+2 near phi_rem = 0 or 360/P (Table 8), and a "
           "different N/N+1 sequence even where the range stays N..N+1; revolution-rate lines in the residual spectrum";
  }
  std::vector<ParamSpec> params() const override {
    return {
        {"theta_e", "deg", "largest misplacement; offsets drawn per 'pattern'", ParamKind::Real, 0.0, 180.0, ""},
        {"offsets", "deg", "explicit offsets d_0;d_1;...;d_(P-1) (instead of theta_e)", ParamKind::RealList, -180.0,
         180.0, ""},
        {"pattern", "-", "random (uniform in +-theta_e, seeded), eccentric (theta_e sin(2 pi k/P + phase): once per "
                         "revolution), alternating (+theta_e, -theta_e, ...: Example 7)",
         ParamKind::Text, 0, 0, "random"},
        {"phase", "deg", "phase of the eccentric pattern", ParamKind::Real, -360.0, 360.0, "0"},
        {"seed", "-", "seed of the random pattern (default: the run's --seed)", ParamKind::Integer, 0.0, 9.0e15, ""},
    };
  }
  std::string checkForSimulation(const Params& p, const SimSetup& s) const override {
    if (p.has("offsets")) {
      if (p.has("theta_e")) {
        return "nonuniformity: give either offsets or theta_e, not both";
      }
      const auto v = p.realList("offsets");
      if (v.size() != static_cast<std::size_t>(s.pulsesPerRev)) {
        return "nonuniformity: " + std::to_string(v.size()) + " offsets given for " + std::to_string(s.pulsesPerRev) +
               " pulses per revolution (need exactly P)";
      }
      return "";
    }
    if (!p.has("theta_e")) {
      return "nonuniformity: needs theta_e=DEG (or offsets=d0;d1;...)";
    }
    const std::string pat = p.text("pattern", "random");
    if (pat != "random" && pat != "eccentric" && pat != "alternating") {
      return "nonuniformity: pattern='" + pat + "' is not one of random, eccentric, alternating";
    }
    if (p.real("theta_e", 0.0) >= 360.0 / s.pulsesPerRev) {
      return "nonuniformity: theta_e must be below one pulse spacing 360/P = " + formatReal(360.0 / s.pulsesPerRev) +
             " deg";
    }
    return "";
  }
  void simGeometry(const Params& p, const SimSetup& s, Rng& rng, std::vector<double>& offsetsDeg) const override {
    offsetsDeg.assign(static_cast<std::size_t>(s.pulsesPerRev), 0.0);
    if (p.has("offsets")) {
      offsetsDeg = p.realList("offsets");
      return;
    }
    const double te = p.real("theta_e", 0.0);
    const std::string pat = p.text("pattern", "random");
    Rng own = p.has("seed") ? Rng::forStream(static_cast<std::uint64_t>(p.integer("seed", 0)), name()) : rng;
    for (std::size_t k = 0; k < offsetsDeg.size(); ++k) {
      if (pat == "eccentric") {
        offsetsDeg[k] = te * std::sin(6.283185307179586 * static_cast<double>(k) / s.pulsesPerRev +
                                      p.real("phase", 0.0) * 3.141592653589793 / 180.0);
      } else if (pat == "alternating") {
        offsetsDeg[k] = (k % 2 == 0) ? te : -te;
      } else {
        offsetsDeg[k] = own.uniform(-te, te);
      }
    }
  }
};

}  // namespace

const Effect& nonuniformityEffect() {
  static const Nonuniformity e;
  return e;
}

}  // namespace rwtacho::effects
