#include "rwtacho/effects/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rwtacho::effects {

namespace {
constexpr double kDegPerSecPerRpm = 6.0;
constexpr double kTwoPi = 6.283185307179586;
constexpr int kMaxNewtonIterations = 200;

// A safeguarded Newton iteration for an increasing function on [lo, hi] with f(lo) <= 0 <= f(hi).
template <typename F, typename D>
double solveIncreasing(F f, D df, double lo, double hi, double x0, double tol) {
  double x = std::clamp(x0, lo, hi);
  for (int i = 0; i < kMaxNewtonIterations; ++i) {
    const double fx = f(x);
    if (fx == 0.0) {
      return x;
    }
    if (fx < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    if (hi - lo <= tol) {
      return 0.5 * (lo + hi);
    }
    const double d = df(x);
    double next = (d > 0.0) ? x - fx / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    }
    if (std::fabs(next - x) <= tol) {
      return next;
    }
    x = next;
  }
  return 0.5 * (lo + hi);
}

double ulpTol(double x) { return 8.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(x)); }
}  // namespace

void Trajectory::addRamp(double tStartSec, double durationSec, double rateRpmPerSec) {
  ramps_.push_back(Ramp{tStartSec, durationSec, rateRpmPerSec});
  constant_ = false;
}

void Trajectory::addStep(double tAtSec, double deltaRpm) {
  steps_.push_back(Step{tAtSec, deltaRpm});
  constant_ = false;
}

void Trajectory::addSine(double ampRpm, double periodSec, double phaseDeg) {
  sines_.push_back(Sine{ampRpm, periodSec, phaseDeg * kTwoPi / 360.0});
  constant_ = false;
}

void Trajectory::setProfile(std::vector<std::pair<double, double>> points) {
  profile_ = std::move(points);
  constant_ = false;
}

void Trajectory::addAngleTerm(std::shared_ptr<const AngleTerm> term) {
  terms_.push_back(std::move(term));
  constant_ = false;
}

double Trajectory::linearSpeedRpm(double t) const {
  if (!segs_.empty()) {
    t = std::clamp(t, 0.0, tEnd_);  // before and after the run the wheel holds its end speeds
  }
  double w = rpm0_;
  if (!profile_.empty()) {
    if (t <= profile_.front().first) {
      w = profile_.front().second;
    } else if (t >= profile_.back().first) {
      w = profile_.back().second;
    } else {
      const auto it = std::upper_bound(profile_.begin(), profile_.end(), t,
                                       [](double v, const std::pair<double, double>& p) { return v < p.first; });
      const auto& b = *it;
      const auto& a = *(it - 1);
      w = a.second + (b.second - a.second) * (t - a.first) / (b.first - a.first);
    }
  }
  for (const Ramp& r : ramps_) {
    const double end = r.dur > 0.0 ? r.dur : std::numeric_limits<double>::infinity();
    w += r.rate * std::clamp(t - r.t0, 0.0, end);
  }
  for (const Step& s : steps_) {
    w += (t >= s.t) ? s.delta : 0.0;
  }
  return w;
}

double Trajectory::linearSlope(double t) const {
  double a = 0.0;
  if (profile_.size() >= 2 && t >= profile_.front().first && t < profile_.back().first) {
    const auto it = std::upper_bound(profile_.begin(), profile_.end(), t,
                                     [](double v, const std::pair<double, double>& p) { return v < p.first; });
    const auto& b = *it;
    const auto& p = *(it - 1);
    a += (b.second - p.second) / (b.first - p.first);
  }
  for (const Ramp& r : ramps_) {
    const bool active = t >= r.t0 && (r.dur <= 0.0 || t < r.t0 + r.dur);
    a += active ? r.rate : 0.0;
  }
  return a;
}

std::string Trajectory::finalize(double tEndSec) {
  tEnd_ = tEndSec;
  std::vector<double> bp{0.0};
  for (const Ramp& r : ramps_) {
    bp.push_back(r.t0);
    if (r.dur > 0.0) {
      bp.push_back(r.t0 + r.dur);
    }
  }
  for (const Step& s : steps_) {
    bp.push_back(s.t);
  }
  for (const auto& p : profile_) {
    bp.push_back(p.first);
  }
  std::sort(bp.begin(), bp.end());
  bp.erase(std::unique(bp.begin(), bp.end()), bp.end());
  bp.erase(std::remove_if(bp.begin(), bp.end(), [&](double t) { return t < 0.0 || t > tEndSec; }), bp.end());
  if (bp.empty() || bp.front() != 0.0) {
    bp.insert(bp.begin(), 0.0);
  }

  segs_.clear();
  double theta = startDeg_;
  double minSpeed = std::numeric_limits<double>::infinity();
  double maxSpeed = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < bp.size(); ++i) {
    const double t0 = bp[i];
    const double w0 = linearSpeedRpm(t0) * kDegPerSecPerRpm;
    const double a = linearSlope(t0) * kDegPerSecPerRpm;
    segs_.push_back(Segment{t0, theta, w0, a});
    const double t1 = (i + 1 < bp.size()) ? bp[i + 1] : tEndSec;
    const double dt = t1 - t0;
    const double w1 = w0 + a * dt;
    minSpeed = std::min({minSpeed, w0, w1});
    maxSpeed = std::max({maxSpeed, w0, w1});
    theta += w0 * dt + 0.5 * a * dt * dt;
    if (i + 1 == bp.size()) {
      // After tEnd the wheel holds its final speed: edge streams look ahead past the last
      // sample, and an extrapolated ramp could otherwise stop or reverse there.
      segs_.push_back(Segment{tEndSec, theta, w1, 0.0});
    }
  }
  double sineSpeed = 0.0;
  for (const Sine& s : sines_) {
    sineSpeed += std::fabs(s.amp) * kDegPerSecPerRpm;
  }
  maxTermDeg_ = 0.0;
  for (const auto& term : terms_) {
    maxTermDeg_ += term->maxAbsOffsetDeg();
  }
  const double lo = minSpeed - sineSpeed;
  const double hi = maxSpeed + sineSpeed;
  if (lo > 0.0) {
    direction_ = 1;
    minAbsSpeedDegPerSec_ = lo;
  } else if (hi < 0.0) {
    direction_ = -1;
    minAbsSpeedDegPerSec_ = -hi;
  } else if (minSpeed == 0.0 && maxSpeed == 0.0 && sines_.empty()) {
    direction_ = 0;
    minAbsSpeedDegPerSec_ = 0.0;
  } else {
    return "the speed profile reaches or crosses 0 rpm (range " + std::to_string(lo / kDegPerSecPerRpm) + " .. " +
           std::to_string(hi / kDegPerSecPerRpm) +
           " rpm); a reversal is not supported: keep the speed on one side of 0";
  }
  return "";
}

double Trajectory::speedRpm(double tSec) const {
  double w = linearSpeedRpm(tSec);
  for (const Sine& s : sines_) {
    w += s.amp * std::sin(kTwoPi * tSec / s.period + s.phaseRad);
  }
  if (!terms_.empty()) {
    double slope = 0.0;
    const double b = baseAngleDeg(tSec);
    for (const auto& term : terms_) {
      slope += term->slope(b);
    }
    w *= 1.0 + slope;
  }
  return w;
}

double Trajectory::sineAngleDeg(double t) const {
  double a = 0.0;
  for (const Sine& s : sines_) {
    a -= s.amp * kDegPerSecPerRpm * s.period / kTwoPi *
         (std::cos(kTwoPi * t / s.period + s.phaseRad) - std::cos(s.phaseRad));
  }
  return a;
}

double Trajectory::sineSpeedDegPerSec(double t) const {
  double w = 0.0;
  for (const Sine& s : sines_) {
    w += s.amp * kDegPerSecPerRpm * std::sin(kTwoPi * t / s.period + s.phaseRad);
  }
  return w;
}

double Trajectory::linearAngleDeg(double t) const {
  if (segs_.empty()) {
    return startDeg_ + rpm0_ * kDegPerSecPerRpm * t;
  }
  auto it = std::upper_bound(segs_.begin(), segs_.end(), t, [](double v, const Segment& s) { return v < s.t0; });
  if (it == segs_.begin()) {
    // Before t = 0 the wheel turns at its initial speed (a ramp starting at 0 must not be
    // extrapolated backwards: its speed could cross zero and the start angle would be wrong).
    const Segment& s0 = segs_.front();
    return s0.theta0 + s0.omega0 * (t - s0.t0);
  }
  const Segment& s = *(it - 1);
  const double tau = t - s.t0;
  return s.theta0 + s.omega0 * tau + 0.5 * s.alpha * tau * tau;
}

double Trajectory::baseAngleDeg(double tSec) const { return linearAngleDeg(tSec) + sineAngleDeg(tSec); }

double Trajectory::angleDeg(double tSec) const {
  const double b = baseAngleDeg(tSec);
  double a = b;
  for (const auto& term : terms_) {
    a += term->offsetDeg(b);
  }
  return a;
}

double Trajectory::timeOfLinearAngle(double deg) const {
  if (segs_.empty() || direction_ == 0) {
    return std::numeric_limits<double>::infinity();
  }
  const double dir = direction_;
  // theta0 is monotone in the direction of motion: find the last segment starting before `deg`.
  auto it = std::upper_bound(segs_.begin(), segs_.end(), deg * dir,
                             [dir](double v, const Segment& s) { return v < s.theta0 * dir; });
  if (it == segs_.begin()) {
    const Segment& s0 = segs_.front();  // before t = 0: the initial speed, held (linearAngleDeg)
    return s0.t0 + (deg - s0.theta0) / s0.omega0;
  }
  const Segment& s = *(it - 1);
  const double d = deg - s.theta0;
  const double w = s.omega0;
  const double a = s.alpha;
  if (std::fabs(a) * std::fabs(d) < 1e-14 * w * w) {
    return s.t0 + d / w;
  }
  // a/2 tau^2 + w tau - d = 0, the root on the side of motion, in the cancellation-free form
  const double disc = std::max(0.0, w * w + 2.0 * a * d);
  const double root = std::sqrt(disc);
  const double denom = w + (w >= 0.0 ? root : -root);
  return s.t0 + (denom != 0.0 ? 2.0 * d / denom : 0.0);
}

double Trajectory::timeOfBaseAngle(double deg) const {
  if (sines_.empty()) {
    return timeOfLinearAngle(deg);
  }
  double span = 0.0;
  for (const Sine& s : sines_) {
    span += std::fabs(s.amp) * kDegPerSecPerRpm * s.period / kTwoPi * 2.0;
  }
  const double dir = direction_;
  const double tA = timeOfLinearAngle(deg - dir * span);
  const double tB = timeOfLinearAngle(deg + dir * span);
  const double lo = std::min(tA, tB) - 1e-9;
  const double hi = std::max(tA, tB) + 1e-9;
  auto f = [&](double t) { return (baseAngleDeg(t) - deg) * dir; };
  auto df = [&](double t) {
    const double tau = t;
    const double lin = linearSpeedRpm(tau) * kDegPerSecPerRpm;
    return (lin + sineSpeedDegPerSec(tau)) * dir;
  };
  return solveIncreasing(f, df, lo, hi, timeOfLinearAngle(deg), std::max(kTimeTolSec, ulpTol(hi)));
}

double Trajectory::baseAngleOfAngle(double deg) const {
  if (terms_.empty()) {
    return deg;
  }
  auto g = [&](double b) {
    double a = b;
    for (const auto& term : terms_) {
      a += term->offsetDeg(b);
    }
    return a - deg;
  };
  auto dg = [&](double b) {
    double s = 1.0;
    for (const auto& term : terms_) {
      s += term->slope(b);
    }
    return s;
  };
  const double m = maxTermDeg_ + 1e-9;
  return solveIncreasing(g, dg, deg - m, deg + m, deg, ulpTol(deg) * 4.0);
}

double Trajectory::timeOfAngle(double deg) const { return timeOfBaseAngle(baseAngleOfAngle(deg)); }

double Trajectory::meanRpm() const {
  if (tEnd_ <= 0.0) {
    return rpm0_;
  }
  return (angleDeg(tEnd_) - angleDeg(0.0)) / (kDegPerSecPerRpm * tEnd_);
}

}  // namespace rwtacho::effects
