// speed_ripple: a speed ripple locked to the rotor angle, k cycles per revolution (cogging,
// torque ripple of the motor). Forward model: w = w_b (1 + a sin(k theta_b + psi)), i.e. the angle
// theta = theta_b - (a/k) [cos(k theta_b + psi) - cos psi] (radians), with a = amplitude / |rpm|.
#include <cmath>

#include "effect_common.hpp"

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
    traj.addAngleTerm(std::make_shared<RippleTerm>(fraction(p, s), p.real("k", 1.0), p.real("phase", 0.0) / kDegPerRad));
    return "";
  }

 private:
  static double fraction(const Params& p, const SimSetup& s) {
    return p.has("fraction") ? p.real("fraction", 0.0) : p.real("amplitude", 0.0) / std::fabs(s.rpm);
  }
};

}  // namespace

const Effect& speedRippleEffect() {
  static const SpeedRipple e;
  return e;
}

}  // namespace rwtacho::effects
