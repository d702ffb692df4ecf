// structural_mode: a speed oscillation at a fixed frequency in time, not locked to the rotor
// angle: a resonance of the structure the wheel is mounted on, or of the wheel's own bearing
// suspension. Written in docs/tutorial-analysis-loop.md as the example of adding an effect; copy
// it to src/effects/ and add one line to src/effects/registry.cpp to make it part of the library.
//
// Forward model (simulator): the speed gains amplitude * sin(2 pi freq t + phase) rpm.
// Model term (analysis): the wheel angle gains A sin(2 pi f t) + B cos(2 pi f t): two linear
// trajectory bases; f is found from the spectrum of the bracket residuals and refined by
// likelihood.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "rwtacho/numeric/fft.hpp"
#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

class ModeBasis final : public TrajectoryBasis {
 public:
  explicit ModeBasis(double freqHz) : f_(freqHz) {}
  int size() const override { return 2; }
  int maxNonZero() const override { return 2; }
  int eval(const BasisContext& ctx, std::size_t n, int* index, double* value) const override {
    const double a = 2.0 * kPi * f_ * ctx.tSec[n];
    index[0] = 0;
    index[1] = 1;
    value[0] = std::sin(a);
    value[1] = std::cos(a);
    return 2;
  }

 private:
  double f_;
};

class StructuralModeTerm final : public TermBase<StructuralModeTerm> {
 public:
  using TermBase::TermBase;
  StructuralModeTerm(const StructuralModeTerm& o)
      : TermBase(o), freq_(o.freq_), fixedFreq_(o.fixedFreq_), coef_(o.coef_) {}

  std::string setFixed(const Params& p) override {
    if (p.has("amplitude") || p.has("phase")) {
      return "structural_mode: the analysis fits amplitude and phase; give freq=HZ to fix the frequency";
    }
    if (p.has("freq")) {
      freq_ = p.real("freq", 1.0);
      fixedFreq_ = true;
    }
    return "";
  }
  void contribute(ModelSlots& s) override {
    basis_ = std::make_unique<ModeBasis>(freq_);
    addBasis(s, basis_.get(), &coef_, false);
  }
  void fit(FitContext& ctx) override {
    const double ts = ctx.tsSec();
    const double duration = static_cast<double>(ctx.samples()) * ts;
    std::vector<double> candidates;
    if (fixedFreq_) {
      candidates.push_back(freq_);
    } else {
      // the current model's bracket residuals carry the oscillation's angle (and the counts'
      // quantisation, spread over all frequencies): take the strongest lines below Nyquist
      std::size_t m = 0;
      const std::vector<double> p = numeric::powerSpectrum(ctx.bracketResiduals(), m);
      std::vector<std::pair<double, std::size_t>> peaks;
      for (std::size_t k = 3; k + 1 < p.size(); ++k) {
        if (p[k] >= p[k - 1] && p[k] >= p[k + 1]) {
          peaks.emplace_back(p[k], k);
        }
      }
      std::sort(peaks.rbegin(), peaks.rend());
      for (std::size_t i = 0; i < peaks.size() && i < 4; ++i) {
        candidates.push_back(static_cast<double>(peaks[i].second) / static_cast<double>(m) / ts);
      }
    }
    double bestLl = -INFINITY;
    double bestF = candidates.empty() ? 1.0 : candidates.front();
    for (double f : candidates) {
      freq_ = f;
      coef_.clear();
      const double ll = ctx.refitStructureQuick(2);
      if (ll > bestLl) {
        bestLl = ll;
        bestF = f;
      }
    }
    if (!fixedFreq_) {
      // refine: the likelihood is sharp in f (a width of about 1/duration)
      const double df = 1.0 / duration;
      const numeric::Maximum best = numeric::goldenMaximize(
          [&](double f) {
            freq_ = f;
            return ctx.refitStructureQuick(1);
          },
          bestF - df, bestF + df, 12);
      bestF = best.value > bestLl ? best.x : bestF;
    }
    freq_ = bestF;
    ctx.refitStructure();
  }
  int degreesOfFreedom(int) const override { return fixedFreq_ ? 2 : 3; }
  std::vector<FittedParam> fitted(const FitContext& ctx) const override {
    const double a = coef_.size() > 1 ? std::hypot(coef_[0], coef_[1]) : 0.0;  // angle, pulse spacings
    const double amplitudeRpm = a * 2.0 * kPi * freq_ * 60.0 / ctx.pulsesPerRev();
    const double phase = coef_.size() > 1 ? std::atan2(coef_[1], coef_[0]) * kDegPerRad : 0.0;
    return {{"freq", freq_, -1.0, "Hz"}, {"amplitude", amplitudeRpm, -1.0, "rpm"}, {"phase", phase, -1.0, "deg"}};
  }
  std::string evidence(const FitContext& ctx) const override {
    const auto f = fitted(ctx);
    std::ostringstream o;
    o.precision(4);
    o << "the wheel phase oscillates at " << f[0].value << " Hz, not locked to the rotation: a speed oscillation of "
      << f[1].value << " rpm, as a structural resonance would cause";
    return o.str();
  }

 private:
  double freq_ = 1.0;
  bool fixedFreq_ = false;
  std::vector<double> coef_;
  std::unique_ptr<ModeBasis> basis_;
};

class StructuralMode final : public Effect {
 public:
  std::string name() const override { return "structural_mode"; }
  std::string summary() const override {
    return "speed oscillation at a fixed frequency in time (a structural resonance), not locked to the rotor";
  }
  std::string signature() const override {
    return "a line at a fixed frequency in Hz in the residual spectrum, at no whole number of cycles per revolution";
  }
  std::vector<ParamSpec> params() const override {
    return {
        {"freq", "Hz", "oscillation frequency", ParamKind::Real, 1e-4, 1e4, ""},
        {"amplitude", "rpm", "speed oscillation amplitude", ParamKind::Real, 0.0, 1e5, ""},
        {"phase", "deg", "phase at t = 0", ParamKind::Real, -360.0, 360.0, "0"},
    };
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return (p.has("freq") && p.has("amplitude")) ? "" : "structural_mode: needs freq=HZ and amplitude=RPM";
  }
  std::string simTrajectory(const Params& p, const SimSetup&, Trajectory& traj) const override {
    traj.addSine(p.real("amplitude", 0.0), 1.0 / p.real("freq", 1.0), p.real("phase", 0.0));
    return "";
  }
  std::unique_ptr<ModelTerm> makeTerm() const override { return std::make_unique<StructuralModeTerm>(*this); }
};

}  // namespace

const Effect& structuralModeEffect() {
  static const StructuralMode e;
  return e;
}

}  // namespace rwtacho::effects
