// speed_ripple: a speed ripple locked to the rotor angle, k cycles per revolution (cogging,
// torque ripple of the motor). Forward model: w = w_b (1 + a sin(k theta_b + psi)), i.e. the angle
// theta = theta_b - (a/k) [cos(k theta_b + psi) - cos psi] (radians), with a = amplitude / |rpm|.
#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

class RippleTerm final : public AngleTerm {
 public:
  RippleTerm(double fraction, double k, double phaseRad) : a_(fraction), k_(k), psi_(phaseRad) {}
  double offsetDeg(double baseDeg) const override {
    const double th = baseDeg / kDegPerRad;
    return -(a_ / k_) * (std::cos(k_ * th + psi_) - std::cos(psi_)) * kDegPerRad;
  }
  double slope(double baseDeg) const override { return a_ * std::sin(k_ * baseDeg / kDegPerRad + psi_); }
  double maxAbsOffsetDeg() const override { return 2.0 * std::fabs(a_ / k_) * kDegPerRad; }

 private:
  double a_, k_, psi_;
};

class SpeedRipple final : public Effect {
 public:
  std::string name() const override { return "speed_ripple"; }
  std::string summary() const override {
    return "speed ripple k times per revolution, locked to the rotor angle (motor cogging/torque ripple)";
  }
  std::string signature() const override {
    return "counts vary with the wheel phase at k cycles per revolution; at constant speed it looks like a "
           "sinusoidal pulse misplacement of amplitude (a/k) rad";
  }
  std::vector<ParamSpec> params() const override {
    return {
        {"k", "1/rev", "ripple cycles per revolution", ParamKind::Real, 0.01, 1000.0, "1"},
        {"amplitude", "rpm", "ripple amplitude at the initial speed --rpm (a = amplitude/|rpm|)", ParamKind::Real, 0.0,
         1e6, ""},
        {"fraction", "-", "ripple amplitude as a fraction a of the speed (instead of amplitude)", ParamKind::Real, 0.0,
         0.99, ""},
        {"phase", "deg", "ripple phase psi", ParamKind::Real, -360.0, 360.0, "0"},
    };
  }
  std::string checkForSimulation(const Params& p, const SimSetup& s) const override {
    if (p.has("amplitude") == p.has("fraction")) {
      return "speed_ripple: give exactly one of amplitude=RPM or fraction=A";
    }
    if (p.has("amplitude") && s.rpm == 0.0) {
      return "speed_ripple: amplitude in rpm needs a non-zero --rpm (or use fraction=)";
    }
    if (fraction(p, s) >= 1.0) {
      return "speed_ripple: amplitude must stay below the speed (a = " + formatReal(fraction(p, s)) + ")";
    }
    return "";
  }
  std::string simTrajectory(const Params& p, const SimSetup& s, Trajectory& traj) const override {
    traj.addAngleTerm(
        std::make_shared<RippleTerm>(fraction(p, s), p.real("k", 1.0), p.real("phase", 0.0) / kDegPerRad));
    return "";
  }
  std::unique_ptr<ModelTerm> makeTerm() const override;

 private:
  static double fraction(const Params& p, const SimSetup& s) {
    return p.has("fraction") ? p.real("fraction", 0.0) : p.real("amplitude", 0.0) / std::fabs(s.rpm);
  }
};

}  // namespace

/// Analysis side: the ripple's angle offset -(a/k) cos(k theta + psi) is linear in
/// (a sin psi, a cos psi) once k is chosen, so it enters the engine as two trajectory bases
/// sin(k theta), cos(k theta) of the wheel angle theta = 2 pi u / P; k is chosen by likelihood
/// among the strongest revolution harmonics of the bracket residuals.
///
/// With ref_rpm there are two readings of the reference: it may be the smooth mean speed, or the
/// instantaneous speed including the ripple (SUMMARY's "true speed at that instant"). In the
/// second case the reference's own trapezoid integral already contains the ripple's speed
/// samples, w_n (1 + a sin(k theta_n + psi)), which must be taken out again; that correction is
/// linear in the same two coefficients. The term fits both readings and keeps the better.
class RippleBasis final : public TrajectoryBasis {
 public:
  RippleBasis(int k, bool refHasRipple) : k_(k), refHasRipple_(refHasRipple) {}
  int size() const override { return 2; }
  int maxNonZero() const override { return 2; }
  void prepare(const BasisContext& ctx) const override {
    intSin_.assign(ctx.boundaries, 0.0);
    intCos_.assign(ctx.boundaries, 0.0);
    if (!refHasRipple_) {
      return;
    }
    // trapezoid integrals of w sin(k theta) and w cos(k theta), as the reference was integrated
    for (std::size_t n = 1; n < ctx.boundaries; ++n) {
      const double dt = ctx.tSec[n] - ctx.tSec[n - 1];
      const double a0 = theta(ctx, n - 1);
      const double a1 = theta(ctx, n);
      intSin_[n] =
          intSin_[n - 1] + 0.5 * dt * (ctx.nominalSpeed[n - 1] * std::sin(a0) + ctx.nominalSpeed[n] * std::sin(a1));
      intCos_[n] =
          intCos_[n - 1] + 0.5 * dt * (ctx.nominalSpeed[n - 1] * std::cos(a0) + ctx.nominalSpeed[n] * std::cos(a1));
    }
  }
  int eval(const BasisContext& ctx, std::size_t n, int* index, double* value) const override {
    const double th = theta(ctx, n);
    const double c = 2.0 * kPi * k_ / ctx.pulsesPerRev;
    index[0] = 0;
    index[1] = 1;
    value[0] = std::sin(th) - (refHasRipple_ ? c * intCos_[n] : 0.0);
    value[1] = std::cos(th) + (refHasRipple_ ? c * intSin_[n] : 0.0);
    return 2;
  }

 private:
  double theta(const BasisContext& ctx, std::size_t n) const {
    return 2.0 * kPi * ctx.uBase[n] / ctx.pulsesPerRev * k_;
  }
  int k_;
  bool refHasRipple_;
  mutable std::vector<double> intSin_;
  mutable std::vector<double> intCos_;
};

class SpeedRippleTerm final : public TermBase<SpeedRippleTerm> {
 public:
  using TermBase::TermBase;
  SpeedRippleTerm(const SpeedRippleTerm& o)
      : TermBase(o), k_(o.k_), fixedK_(o.fixedK_), refHasRipple_(o.refHasRipple_), coef_(o.coef_) {}
  std::string setFixed(const Params& p) override {
    if (p.has("amplitude") || p.has("fraction") || p.has("phase")) {
      return "speed_ripple: the analysis fits amplitude and phase; give k=K to fix the order only";
    }
    if (p.has("k")) {
      k_ = static_cast<int>(std::lround(p.real("k", 1.0)));
      fixedK_ = true;
    }
    return "";
  }
  void contribute(ModelSlots& s) override {
    basis_ = std::make_unique<RippleBasis>(k_, refHasRipple_ && s.hasReference);
    addBasis(s, basis_.get(), &coef_, false);
  }
  void fit(FitContext& ctx) override {
    if (warm(ctx) && !coef_.empty()) {
      ctx.refitStructure();  // accepted before (ModelTerm::warm): its order and variant stay
      return;
    }
    const int p = ctx.pulsesPerRev();
    std::vector<int> candidates;
    if (fixedK_) {
      candidates.push_back(k_);
    } else {
      // k and P - k give the same pattern at the pulses, so k = 1..P/2 covers every case; a quick
      // trial fit of each order (one path/fit pass) picks the three most promising
      const int kMax = std::max(1, std::min(p / 2, 24));
      std::vector<std::pair<double, int>> trial;
      for (int k = 1; k <= kMax; ++k) {
        double best = -INFINITY;
        for (int variant = 0; variant < (ctx.hasReference() ? 2 : 1); ++variant) {
          k_ = k;
          refHasRipple_ = variant == 1;
          coef_.clear();
          best = std::max(best, ctx.refitStructureQuick(1));
        }
        trial.emplace_back(best, k);
      }
      std::sort(trial.rbegin(), trial.rend());
      for (std::size_t i = 0; i < trial.size() && i < 3; ++i) {
        candidates.push_back(trial[i].second);
      }
    }
    double bestLl = -INFINITY;
    int bestK = candidates.front();
    bool bestVariant = false;
    for (int k : candidates) {
      for (int variant = 0; variant < (ctx.hasReference() ? 2 : 1); ++variant) {
        k_ = k;
        refHasRipple_ = variant == 1;
        coef_.clear();
        const double ll = ctx.refitStructure();
        if (ll > bestLl) {
          bestLl = ll;
          bestK = k;
          bestVariant = refHasRipple_;
        }
      }
    }
    k_ = bestK;
    refHasRipple_ = bestVariant;
    coef_.clear();
    ctx.refitStructure();
  }
  int degreesOfFreedom(int) const override { return fixedK_ ? 2 : 3; }
  std::vector<FittedParam> fitted(const FitContext& ctx) const override {
    const double alpha = coef_.size() > 0 ? coef_[0] : 0.0;
    const double beta = coef_.size() > 1 ? coef_[1] : 0.0;
    const double ap = std::hypot(alpha, beta);  // angle amplitude, pulse spacings
    const double a = ap * 2.0 * kPi * k_ / ctx.pulsesPerRev();
    const double psi = std::atan2(alpha, -beta) * kDegPerRad;
    const double meanRpm = meanSpeed(ctx) * 60.0 / ctx.pulsesPerRev();
    return {{"k", static_cast<double>(k_), -1.0, "1/rev"},
            {"amplitude", a * meanRpm, -1.0, "rpm"},
            {"fraction", a, -1.0, "-"},
            {"phase", psi, -1.0, "deg"},
            {"angle_amplitude", ap * 360.0 / ctx.pulsesPerRev(), -1.0, "deg"}};
  }
  std::string evidence(const FitContext& ctx) const override {
    const auto f = fitted(ctx);
    std::ostringstream o;
    o.precision(3);
    o << "the counts vary with the wheel angle " << k_ << " time(s) per revolution: a speed ripple of " << f[1].value
      << " rpm (" << f[2].value * 100.0 << " % of the speed, angle amplitude " << f[4].value
      << " deg) explains it. At one constant speed this is indistinguishable from a sinusoidal pulse misplacement "
         "of the same amplitude; a second speed or a resolved ref_rpm tells them apart";
    return o.str();
  }

 private:
  int k_ = 1;
  bool fixedK_ = false;
  bool refHasRipple_ = false;
  std::vector<double> coef_;
  std::unique_ptr<RippleBasis> basis_;
};

std::unique_ptr<ModelTerm> SpeedRipple::makeTerm() const { return std::make_unique<SpeedRippleTerm>(*this); }

const Effect& speedRippleEffect() {
  static const SpeedRipple e;
  return e;
}

}  // namespace rwtacho::effects
