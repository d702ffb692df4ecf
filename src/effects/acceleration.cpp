// acceleration: the speed changes inside and across samples (ramps from torque commands, steps,
// a sinusoid, or a measured profile). Forward model: the trajectory of effects/trajectory.hpp,
// inverted exactly for every edge.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "rwtacho/io/csv.hpp"
#include "term_common.hpp"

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
        {"profile", "-", "CSV file of t,rpm points (s, rpm), linearly interpolated, replaces --rpm", ParamKind::Text, 0,
         0, ""},
        {"segments", "-", "analysis only: segments of the fitted piecewise-linear speed (default: chosen by BIC)",
         ParamKind::Integer, 1.0, 4096.0, ""},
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
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

/// u(t) as a quadratic B-spline in time on K uniform segments: a piecewise-linear speed with a
/// continuous profile, whatever the shape (ramp, steps smoothed over a segment, sinusoid).
class SplineBasis final : public TrajectoryBasis {
 public:
  /// dropFirst: leave out the first B-spline, so that with the engine's own phase column the
  /// bases still span the same space (used with a reference, where the correction must be able
  /// to vanish exactly: zero coefficients give back the reference's trajectory).
  SplineBasis(int segments, bool dropFirst) : k_(segments), drop_(dropFirst ? 1 : 0) {}
  int size() const override { return k_ + 2 - drop_; }
  int maxNonZero() const override { return 3; }
  int eval(const BasisContext& ctx, std::size_t n, int* index, double* value) const override {
    int idx[3];
    double val[3];
    full(ctx, n, idx, val);
    int k = 0;
    for (int j = 0; j < 3; ++j) {
      if (idx[j] - drop_ >= 0) {
        index[k] = idx[j] - drop_;
        value[k] = val[j];
        ++k;
      }
    }
    return k;
  }

 private:
  void full(const BasisContext& ctx, std::size_t n, int* index, double* value) const {
    // uniform knots over the log's span (first to last boundary)
    const double t0 = ctx.tSec[0];
    const double h = (ctx.tSec[ctx.boundaries - 1] - t0) / k_;
    const double x = (ctx.tSec[n] - t0) / h;
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, k_ - 1);
    const double t = x - i;
    index[0] = i;
    index[1] = i + 1;
    index[2] = i + 2;
    value[0] = 0.5 * (1.0 - t) * (1.0 - t);
    value[1] = 0.5 * (-2.0 * t * t + 2.0 * t + 1.0);
    value[2] = 0.5 * t * t;
  }

  int k_;
  int drop_;
};

/// A known ramp (analyze --effect acceleration:rate=R[,start=S]): u += R P/60 (t - S)^2 / 2.
class RampBasis final : public TrajectoryBasis {
 public:
  RampBasis(double rate, double start) : rate_(rate), start_(start) {}
  int size() const override { return 1; }
  int maxNonZero() const override { return 1; }
  int eval(const BasisContext& ctx, std::size_t n, int* index, double* value) const override {
    const double dt = std::max(0.0, ctx.tSec[n] - start_);
    index[0] = 0;
    value[0] = 0.5 * rate_ * ctx.pulsesPerRev / 60.0 * dt * dt;
    return 1;
  }

 private:
  double rate_;
  double start_;
};

class AccelerationTerm final : public TermBase<AccelerationTerm> {
 public:
  using TermBase::TermBase;
  AccelerationTerm(const AccelerationTerm& o)
      : TermBase(o),
        segments_(o.segments_),
        fixedSegments_(o.fixedSegments_),
        rate_(o.rate_),
        start_(o.start_),
        hasRate_(o.hasRate_),
        withRef_(o.withRef_),
        implausible_(o.implausible_),
        coef_(o.coef_) {}
  std::string setFixed(const Params& p) override {
    if (p.has("segments")) {
      segments_ = static_cast<int>(p.integer("segments", 1));
      fixedSegments_ = true;
    }
    if (p.has("rate")) {
      rate_ = p.real("rate", 0.0);
      start_ = p.real("start", 0.0);
      hasRate_ = true;
      fixed_ = true;
    }
    if (p.has("step") || p.has("sine_amp") || p.has("profile")) {
      return "acceleration: the analysis takes rate=RPM_PER_S[,start=S] (a known ramp) or segments=K (a fitted "
             "profile); step, sine and profile shapes are fitted as a profile";
    }
    return "";
  }
  void contribute(ModelSlots& s) override {
    if (hasRate_) {
      ramp_ = std::make_unique<RampBasis>(rate_, start_);
      coef_.assign(1, 1.0);
      addBasis(s, ramp_.get(), &coef_, true);
      return;
    }
    // Without a reference the spline is the whole trajectory (it spans phase and speed, so the
    // engine drops its own); with one it is a correction to the reference's trajectory.
    withRef_ = s.hasReference;
    spline_ = std::make_unique<SplineBasis>(segments_, withRef_);
    addBasis(s, spline_.get(), &coef_, implausible_);  // an implausible profile stays at zero
    s.basesSpanAffine = !withRef_;
  }
  void fit(FitContext& ctx) override {
    const std::size_t n = ctx.samples();
    implausible_ = false;
    if (fixedSegments_) {
      coef_.clear();
      ctx.refitStructure();
      return;
    }
    const int kMax = static_cast<int>(std::min<std::size_t>(64, std::max<std::size_t>(1, n / 40)));
    double bestBic = INFINITY;
    int bestK = 1;
    // accepted before (ModelTerm::warm): its number of segments stays, the profile is refitted
    for (int k = warm(ctx) && !coef_.empty() ? kMax + 1 : 1; k <= kMax; k *= 2) {
      segments_ = k;
      coef_.clear();
      const double ll = ctx.refitStructure();
      const double bic = -2.0 * ll + (k + 2 - (withRef_ ? 1 : 0)) * std::log(static_cast<double>(n));
      if (bic < bestBic) {
        bestBic = bic;
        bestK = k;
      }
    }
    if (!(warm(ctx) && !coef_.empty())) {
      segments_ = bestK;
      coef_.clear();
    }
    ctx.refitStructure();
    if (withRef_ && deviatesFromReference(ctx)) {
      // ref_rpm is the true speed: a fitted profile far from it is not the wheel accelerating
      // but the counts disagreeing with the reference (pulses lost, merged or wrapped). Give
      // the reference back (zero correction): this candidate then explains nothing.
      implausible_ = true;
      std::fill(coef_.begin(), coef_.end(), 0.0);
      ctx.refitStructure();
    }
  }
  /// With a reference: the fitted speed strays more than 5 % of the reference's speed.
  static bool deviatesFromReference(const FitContext& ctx) {
    const auto& w = ctx.speed();
    const auto& ref = ctx.referenceRpm();
    if (ref.empty() || w.size() < ref.size()) {
      return false;
    }
    const double k = 60.0 / ctx.pulsesPerRev();
    double worst = 0.0;
    double scale = 0.0;
    // boundaries and samples align at the end of each sample (gaps aside); the last
    // ref.size() boundaries are the ends of the samples in a gap-free log
    const std::size_t off = w.size() - ref.size();
    for (std::size_t i = 0; i < ref.size(); ++i) {
      worst = std::max(worst, std::fabs(std::fabs(w[off + i]) * k - std::fabs(ref[i])));
      scale = std::max(scale, std::fabs(ref[i]));
    }
    return worst > 0.05 * scale + 1.0;
  }
  int degreesOfFreedom(int) const override { return hasRate_ ? 0 : segments_ + 2 - (withRef_ ? 1 : 0); }
  std::vector<FittedParam> fitted(const FitContext& ctx) const override {
    const auto& w = ctx.speed();
    const double k = 60.0 / ctx.pulsesPerRev();
    if (hasRate_) {
      return {{"rate", rate_, -1.0, "rpm/s"}, {"start", start_, -1.0, "s"}};
    }
    if (w.size() < 2) {
      return {};
    }
    const double duration = ctx.samples() * ctx.tsSec();
    const double first = w.front() * k;
    const double last = w.back() * k;
    double peak = 0.0;
    const std::size_t step = std::max<std::size_t>(1, w.size() / (4 * static_cast<std::size_t>(segments_) + 4));
    for (std::size_t i = step; i < w.size(); i += step) {
      peak = std::max(peak, std::fabs(w[i] - w[i - step]) * k / (step * ctx.tsSec()));
    }
    return {{"rate", (last - first) / duration, -1.0, "rpm/s"},
            {"start_rpm", first, -1.0, "rpm"},
            {"end_rpm", last, -1.0, "rpm"},
            {"peak_accel", peak, -1.0, "rpm/s"},
            {"segments", static_cast<double>(segments_), -1.0, "-"}};
  }
  std::string evidence(const FitContext& ctx) const override {
    const auto f = fitted(ctx);
    std::ostringstream o;
    o.precision(4);
    if (hasRate_) {
      o << "a known ramp of " << rate_ << " rpm/s was added";
      return o.str();
    }
    if (implausible_) {
      return "a speed profile that fits the counts strays more than 5 % from ref_rpm: not an acceleration of the wheel";
    }
    if (f.size() < 4) {
      return "the speed is not constant";
    }
    o << (ctx.hasReference() ? "the wheel does not follow ref_rpm exactly: " : "one constant speed does not fit: ")
      << "the speed goes from " << f[1].value << " to " << f[2].value << " rpm (mean " << f[0].value << " rpm/s, peak "
      << f[3].value << " rpm/s), modelled as a piecewise-linear profile of " << segments_ << " segment(s)";
    return o.str();
  }

 private:
  int segments_ = 1;
  bool fixedSegments_ = false;
  double rate_ = 0.0;
  double start_ = 0.0;
  bool hasRate_ = false;
  bool withRef_ = false;
  bool implausible_ = false;
  std::vector<double> coef_;
  std::unique_ptr<SplineBasis> spline_;
  std::unique_ptr<RampBasis> ramp_;
};

std::unique_ptr<ModelTerm> Acceleration::makeTerm() const { return std::make_unique<AccelerationTerm>(*this); }

}  // namespace

const Effect& accelerationEffect() {
  static const Acceleration e;
  return e;
}

}  // namespace rwtacho::effects
