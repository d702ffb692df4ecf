// acceleration: the speed changes inside and across samples (ramps from torque commands, steps,
// a sinusoid, or a measured profile). Forward model: the trajectory of effects/trajectory.hpp,
// inverted exactly for every edge.
#include "effect_common.hpp"
#include "rwtacho/io/csv.hpp"

namespace rwtacho::effects {

namespace {

class Acceleration final : public Effect {
 public:
  std::string name() const override { return "acceleration"; }
  std::string summary() const override {
    return "wheel speed not constant: ramps (torque commands), steps, a sinusoid or a CSV profile t,rpm";
  }
  std::string signature() const override {
    return "a constant-speed fit drifts: the cumulative count bends away from a straight line, errors grow with "
           "time away from the middle of the log and follow the speed change";
  }
  std::vector<ParamSpec> params() const override {
    return {
        {"rate", "rpm/s", "ramp: speed changes at this rate", ParamKind::Real, -1e6, 1e6, ""},
        {"start", "s", "time the ramp starts", ParamKind::Real, 0.0, 1e9, "0"},
        {"duration", "s", "ramp duration (0: until the end of the run)", ParamKind::Real, 0.0, 1e9, "0"},
        {"step", "rpm", "step: speed jumps by this much at time 'at'", ParamKind::Real, -1e6, 1e6, ""},
        {"at", "s", "time of the step", ParamKind::Real, 0.0, 1e9, ""},
        {"sine_amp", "rpm", "sinusoidal speed variation amplitude", ParamKind::Real, 0.0, 1e6, ""},
        {"sine_period", "s", "period of the sinusoidal variation", ParamKind::Real, 1e-6, 1e9, ""},
        {"sine_phase", "deg", "phase of the sinusoidal variation", ParamKind::Real, -360.0, 360.0, "0"},
        {"profile", "-", "CSV file of t,rpm points (s, rpm), linearly interpolated, replaces --rpm",
         ParamKind::Text, 0, 0, ""},
    };
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    if (!p.has("rate") && !p.has("step") && !p.has("sine_amp") && !p.has("profile")) {
      return "acceleration: give at least one of rate=RPM_PER_S, step=RPM,at=S, sine_amp=RPM,sine_period=S, "
             "profile=FILE";
    }
    if (p.has("step") != p.has("at")) {
      return "acceleration: step and at go together (step=RPM,at=S)";
    }
    if (p.has("sine_amp") != p.has("sine_period")) {
      return "acceleration: sine_amp and sine_period go together";
    }
    return "";
  }
  std::string simTrajectory(const Params& p, const SimSetup&, Trajectory& traj) const override {
    if (p.has("profile")) {
      std::vector<std::pair<double, double>> pts;
      const std::string err = io::readXyTable(p.text("profile", ""), pts, "t", "rpm");
      if (!err.empty()) {
        return "acceleration: profile " + err;
      }
      traj.setProfile(std::move(pts));
    }
    if (p.has("rate")) {
      traj.addRamp(p.real("start", 0.0), p.real("duration", 0.0), p.real("rate", 0.0));
    }
    if (p.has("step")) {
      traj.addStep(p.real("at", 0.0), p.real("step", 0.0));
    }
    if (p.has("sine_amp")) {
      traj.addSine(p.real("sine_amp", 0.0), p.real("sine_period", 1.0), p.real("sine_phase", 0.0));
    }
    return "";
  }
};

}  // namespace

const Effect& accelerationEffect() {
  static const Acceleration e;
  return e;
}

}  // namespace rwtacho::effects
