// nonuniformity: each tacho pulse misplaced by a fixed offset d_k, |d_k| <= theta_e (the paper's
// effect, section 2.2). Forward model: pulse k sits at k*360/P + d_k. Analysis: each offset fitted
// from its brackets on its own (IntervalPlacement, ModelSlots::placement), or fixed.
#include "nonuniformity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {
constexpr double kOneSidedInside = 0.01;  // an offset bounded on one side only: this far inside its bound
constexpr double kMaxOffset = 0.49;       // pulse spacings: an offset stays inside half a spacing
constexpr int kBisections = 60;           // the least-squares compromise of inconsistent brackets
}  // namespace

OffsetEstimate offsetFromBrackets(const std::vector<double>& up, const std::vector<double>& dn) {
  OffsetEstimate e;
  double minUp = std::numeric_limits<double>::infinity();
  double maxDn = -std::numeric_limits<double>::infinity();
  for (double v : up) {
    minUp = std::min(minUp, v);
  }
  for (double v : dn) {
    maxDn = std::max(maxDn, v);
  }
  if (up.empty() && dn.empty()) {
    return e;
  }
  e.known = true;
  if (up.empty() || dn.empty()) {
    // bounded on one side only: the nominal position if it is allowed, else just inside
    const double v = up.empty() ? std::max(0.0, maxDn + kOneSidedInside) : std::min(0.0, minUp - kOneSidedInside);
    e.value = std::clamp(v, -kMaxOffset, kMaxOffset);
    e.error = 0.5;
    return e;
  }
  if (maxDn <= minUp) {
    e.value = 0.5 * (maxDn + minUp);
    e.error = (minUp - maxDn) / std::sqrt(12.0);
    return e;
  }
  // inconsistent brackets (noise): the least-squares compromise, by bisection on the gradient of
  // the squared violations
  double a = maxDn;
  double bnd = minUp;
  if (a > bnd) {
    std::swap(a, bnd);
  }
  auto grad = [&](double x) {
    double gsum = 0.0;
    for (double v : up) {
      gsum += std::max(0.0, x - v);
    }
    for (double v : dn) {
      gsum -= std::max(0.0, v - x);
    }
    return gsum;
  };
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (a + bnd);
    (grad(mid) > 0.0 ? bnd : a) = mid;
  }
  e.value = std::clamp(0.5 * (a + bnd), -kMaxOffset, kMaxOffset);
  double viol = 0.0;
  std::size_t nv = 0;
  for (double v : up) {
    if (e.value > v) {
      viol += (e.value - v) * (e.value - v);
      ++nv;
    }
  }
  for (double v : dn) {
    if (v > e.value) {
      viol += (v - e.value) * (v - e.value);
      ++nv;
    }
  }
  e.error = nv > 0 ? std::sqrt(viol / static_cast<double>(nv)) : 0.0;
  return e;
}

void IntervalPlacement::fitOffsets(const OffsetBrackets& b, std::vector<double>& offsets,
                                   std::vector<double>& errors) const {
  for (std::size_t k = 0; k < b.up.size() && k < offsets.size(); ++k) {
    const OffsetEstimate e = offsetFromBrackets(b.up[k], b.dn[k]);
    if (e.known) {
      offsets[k] = e.value;
    }
    errors[k] = e.error;
  }
}

namespace {

class Nonuniformity final : public Effect {
 public:
  std::string name() const override { return "nonuniformity"; }
  bool singleInstance() const override { return true; }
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
        {"pattern", "-",
         "random (uniform in +-theta_e, seeded), eccentric (theta_e sin(2 pi k/P + phase): once per "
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
  /// The offsets the run drew, mean removed (d0 .. d(P-1)), and theta_e = their largest
  /// magnitude: what fitted() reports, as the fit defines it.
  std::vector<std::pair<std::string, double>> trueParams(const Params& /*p*/,
                                                         const std::vector<double>& offsetsDeg) const override {
    std::vector<std::pair<std::string, double>> out;
    if (offsetsDeg.empty()) {
      return out;
    }
    double mean = 0.0;
    for (double d : offsetsDeg) {
      mean += d / static_cast<double>(offsetsDeg.size());
    }
    double thetaE = 0.0;
    for (double d : offsetsDeg) {
      thetaE = std::max(thetaE, std::fabs(d - mean));
    }
    out.emplace_back("theta_e", thetaE);
    for (std::size_t k = 0; k < offsetsDeg.size(); ++k) {
      out.emplace_back("d" + std::to_string(k), offsetsDeg[k] - mean);
    }
    return out;
  }
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

/// Analysis side: the P offsets from the sample brackets (IntervalPlacement, ModelSlots::placement);
/// this term reports them. Offsets are defined up to a common shift (the wheel's phase), so they
/// are reported relative to their mean.
class NonuniformityTerm final : public TermBase<NonuniformityTerm> {
 public:
  using TermBase::TermBase;
  std::string setFixed(const Params& p) override {
    if (p.has("theta_e") && !p.has("offsets")) {
      return "nonuniformity: the analysis fits the pulse offsets; to fix them give offsets=d0;d1;... (deg)";
    }
    if (p.has("offsets")) {
      offsetsDeg_ = p.realList("offsets");
      fixed_ = true;
    }
    return "";
  }
  void contribute(ModelSlots& s) override {
    if (fixed_) {
      const double spacing = 360.0 / static_cast<double>(offsetsDeg_.size());
      fixedSpacings_.resize(offsetsDeg_.size());
      for (std::size_t k = 0; k < offsetsDeg_.size(); ++k) {
        fixedSpacings_[k] = offsetsDeg_[k] / spacing;
      }
      s.fixedOffsets = &fixedSpacings_;
    } else {
      s.placement = &placement_;
    }
  }
  void fit(FitContext&) override {}  // the offsets are part of the engine's structure fit
  bool fittedByStructure() const override { return true; }
  int degreesOfFreedom(int pulsesPerRev) const override { return fixed_ ? 0 : pulsesPerRev - 1; }
  std::vector<FittedParam> fitted(const FitContext& ctx) const override {
    std::vector<FittedParam> out;
    const double spacing = 360.0 / ctx.pulsesPerRev();
    const auto& d = ctx.offsets();
    const auto& e = ctx.offsetErrors();
    // an offset the counts bound on one side only (error half a spacing or more: a pulse a
    // debounce always drops, one no boundary came near) says nothing about theta_e
    auto informed = [&](std::size_t k) { return k < e.size() && e[k] >= 0.0 && e[k] < 0.5; };
    double mean = 0.0;
    std::size_t nInformed = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (informed(k)) {
        mean += d[k];
        ++nInformed;
      }
    }
    mean /= static_cast<double>(nInformed == 0 ? 1 : nInformed);
    double thetaE = 0.0;
    double err = 0.0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      const double deg = (d[k] - mean) * spacing;
      if (informed(k) && std::fabs(deg) > thetaE) {
        thetaE = std::fabs(deg);
        err = e[k] >= 0.0 ? e[k] * spacing : -1.0;
      }
      out.push_back(FittedParam{"d" + std::to_string(k), deg, e[k] >= 0.0 ? e[k] * spacing : -1.0, "deg", true});
    }
    out.insert(out.begin(), FittedParam{"theta_e", thetaE, err, "deg"});
    return out;
  }
  double misplacementDeg(const FitContext& ctx) const override { return fitted(ctx).front().value; }
  std::string evidence(const FitContext& ctx) const override {
    const auto f = fitted(ctx);
    std::ostringstream o;
    o.precision(3);
    std::size_t worst = 1;
    for (std::size_t i = 1; i < f.size(); ++i) {
      if (std::fabs(f[i].value) > std::fabs(f[worst].value)) {
        worst = i;
      }
    }
    o << "the counts follow a pattern that repeats every revolution: fitting a position for each of the "
      << ctx.pulsesPerRev() << " pulses explains it; the largest misplacement is " << f[0].value << " deg (pulse "
      << (worst - 1) << "), i.e. theta_e ~ " << f[0].value << " deg";
    return o.str();
  }

 private:
  std::vector<double> offsetsDeg_;
  std::vector<double> fixedSpacings_;
  IntervalPlacement placement_;
};

std::unique_ptr<ModelTerm> Nonuniformity::makeTerm() const { return std::make_unique<NonuniformityTerm>(*this); }

}  // namespace

const Effect& nonuniformityEffect() {
  static const Nonuniformity e;
  return e;
}

}  // namespace rwtacho::effects
