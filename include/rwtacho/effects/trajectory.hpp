// The wheel's angle as a function of time, exactly: no time stepping.
//
// The base speed is piecewise linear in time (constant, ramps, steps, a CSV profile), so the base
// angle is piecewise quadratic and is inverted in closed form. Sinusoidal speed terms integrate in
// closed form too; with them present the inverse is found by a safeguarded Newton iteration to
// kTimeTolSec. Angle-domain terms (speed ripple locked to the rotor angle) are added as
// theta = theta_b + Delta(theta_b) and inverted the same way in angle.
//
// Units: seconds, rpm, degrees. 1 rpm = 6 deg/s.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rwtacho::effects {

/// Tolerance of every root found numerically (edge times), seconds.
inline constexpr double kTimeTolSec = 1e-12;

/// A perturbation of the wheel angle that is a function of the base angle: theta = theta_b +
/// offsetDeg(theta_b). Must keep the angle monotone: 1 + slope(theta_b) > 0 everywhere.
class AngleTerm {
 public:
  virtual ~AngleTerm() = default;
  virtual double offsetDeg(double baseDeg) const = 0;
  virtual double slope(double baseDeg) const = 0;  ///< d offset / d theta_b
  virtual double maxAbsOffsetDeg() const = 0;
};

class Trajectory {
 public:
  Trajectory(double rpm0, double startDeg) : rpm0_(rpm0), startDeg_(startDeg) {}

  /// Speed changes at `rateRpmPerSec` from tStart for durationSec (<= 0: until the end).
  void addRamp(double tStartSec, double durationSec, double rateRpmPerSec);
  /// Speed jumps by deltaRpm at tAtSec.
  void addStep(double tAtSec, double deltaRpm);
  /// Speed += amp sin(2 pi t / period + phase).
  void addSine(double ampRpm, double periodSec, double phaseDeg);
  /// The base speed follows (t, rpm) points, linearly interpolated, held outside (replaces rpm0).
  void setProfile(std::vector<std::pair<double, double>> points);
  void addAngleTerm(std::shared_ptr<const AngleTerm> term);

  /// Builds the segments up to tEndSec. Returns "" or an error (e.g. the speed changes sign).
  std::string finalize(double tEndSec);

  double speedRpm(double tSec) const;
  double baseAngleDeg(double tSec) const;
  double angleDeg(double tSec) const;
  /// Time at which angleDeg() reaches `deg` (monotone trajectory), seconds.
  double timeOfAngle(double deg) const;

  bool isConstantSpeed() const { return constant_; }
  /// +1 forward, -1 reverse, 0 stopped.
  int direction() const { return direction_; }
  double rpm0() const { return rpm0_; }
  double startDeg() const { return startDeg_; }
  double meanRpm() const;

 private:
  struct Segment {
    double t0;      // start time, s
    double theta0;  // base angle at t0 without sines, deg
    double omega0;  // speed at t0+ without sines, deg/s
    double alpha;   // deg/s^2 on this segment
  };
  struct Ramp {
    double t0, dur, rate;
  };
  struct Step {
    double t, delta;
  };
  struct Sine {
    double amp, period, phaseRad;
  };
  double linearSpeedRpm(double t) const;  // piecewise-linear part, right-continuous
  double linearSlope(double t) const;     // its slope on the segment starting at t
  double sineAngleDeg(double t) const;
  double sineSpeedDegPerSec(double t) const;
  double linearAngleDeg(double t) const;
  double timeOfLinearAngle(double deg) const;
  double timeOfBaseAngle(double deg) const;
  double baseAngleOfAngle(double deg) const;  // inverts the angle terms

  double rpm0_;
  double startDeg_;
  std::vector<Ramp> ramps_;
  std::vector<Step> steps_;
  std::vector<Sine> sines_;
  std::vector<std::pair<double, double>> profile_;
  std::vector<std::shared_ptr<const AngleTerm>> terms_;
  std::vector<Segment> segs_;
  bool constant_ = true;
  int direction_ = 0;
  double tEnd_ = 0.0;
  double maxTermDeg_ = 0.0;
  double minAbsSpeedDegPerSec_ = 0.0;
};

}  // namespace rwtacho::effects
