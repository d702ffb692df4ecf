// clock_drift: the OBC's sampling clock runs off by a fixed rate, so the true sampling period is
// Ts (1 + ppm 1e-6) while the log keeps nominal times. Forward model: every true sampling instant
// is scaled by (1 + ppm 1e-6). Analysis: one linear trajectory basis (t times the nominal speed).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {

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
    return {{"ppm", "ppm", "sampling period error, parts per million (positive: longer true periods)", ParamKind::Real,
             -1e5, 1e5, ""}};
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
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

/// Analysis side: the true instants are t (1 + eps), so the angle gains eps * t * speed: one linear
/// trajectory basis. Without a reference speed it is the same function as the base speed and
/// cannot be told apart (the fit then gains nothing and the candidate is not chosen).
class DriftBasis final : public TrajectoryBasis {
 public:
  int size() const override { return 1; }
  int maxNonZero() const override { return 1; }
  int eval(const BasisContext& ctx, std::size_t n, int* index, double* value) const override {
    // the nominal speed, not the current trajectory's: a basis that moved with its own
    // coefficient would feed back on itself
    index[0] = 0;
    value[0] = ctx.tSec[n] * ctx.nominalSpeed[n];
    return 1;
  }
};

/// The drift that fits the logged cumulative count best as a digital line: with the wheel at the
/// reference speed and the sampling instants n Ts (1 + eps), boundary n lies at a + E_n + eps D_n
/// pulses (E_n the reference's expected cumulative count, D_n = n Ts times its pulse rate: the
/// drift basis), and a count log without noise says exactly which pulse interval each boundary
/// falls in: C_n <= a + E_n + eps D_n < C_n + 1 (C_n the logged cumulative count). For a given eps
/// the phases a that satisfy every sample leave a slack
///   g(eps) = min_n (C_n + 1 - E_n - eps D_n) - max_n (C_n - E_n - eps D_n),
/// concave in eps; its maximum (golden section over [lo, hi]) is the drift that keeps every
/// boundary furthest inside its interval (where slips or noise make no eps feasible, the one that
/// violates them least). Its precision is the log's own: the spacing of the boundaries' fractional
/// phases (at most 1 / N pulse over N samples), far finer than any fixed scan step.
double digitalLineDrift(const FitContext& ctx, double lo, double hi) {
  const std::vector<std::int64_t>& counts = ctx.counts();
  const std::vector<double>& ref = ctx.referenceRpm();
  const std::size_t n = std::min(counts.size(), ref.size());
  std::vector<double> base(n + 1, 0.0);  // C_n - E_n
  std::vector<double> d(n + 1, 0.0);     // D_n
  double c = 0.0;
  double e = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double rate = std::fabs(ref[i]) * ctx.pulsesPerRev() / 60.0;  // pulses per second
    c += static_cast<double>(counts[i]);
    e += rate * ctx.tsSec();
    base[i + 1] = c - e;
    d[i + 1] = static_cast<double>(i + 1) * ctx.tsSec() * rate;
  }
  auto slack = [&](double eps) {
    double upper = INFINITY;
    double lower = -INFINITY;
    for (std::size_t i = 0; i <= n; ++i) {
      const double v = base[i] - eps * d[i];
      upper = std::min(upper, v + 1.0);
      lower = std::max(lower, v);
    }
    return upper - lower;
  };
  constexpr int kSteps = 80;  // the bracket shrinks by 0.618^80: ~1e-17 of its width
  return numeric::goldenMaximize(slack, lo, hi, kSteps).x;
}

class ClockDriftTerm final : public TermBase<ClockDriftTerm> {
 public:
  static constexpr double kMaxDrift = 0.02;    // 20000 ppm
  static constexpr int kErrorBisections = 10;  // the half-width to 1/1024 of its bracket
  using TermBase::TermBase;
  ClockDriftTerm(const ClockDriftTerm& o) : TermBase(o), coef_(o.coef_), err_(o.err_), clamped_(o.clamped_) {}
  std::string setFixed(const Params& p) override {
    if (p.has("ppm")) {
      coef_.assign(1, p.real("ppm", 0.0) * 1e-6);
      fixed_ = true;
    }
    return "";
  }
  bool identifiable(const FitContext& ctx) const override { return ctx.hasReference(); }
  void contribute(ModelSlots& s) override {
    basis_ = std::make_unique<DriftBasis>();
    if (coef_.empty()) {
      coef_.assign(1, 0.0);
    }
    addBasis(s, basis_.get(), &coef_, fixed_ || clamped_);
  }
  void fit(FitContext& ctx) override {
    clamped_ = false;
    // A drift shifts the wheel phase linearly across the log; a fit started at no drift locks
    // onto the phase of one part of the log when the total shift is a pulse or more. So besides
    // the warm fit from no drift, the drift is scanned, held fixed and the phase fitted afresh
    // at each value: total shifts within 2 pulses of the rate error the totals show (logged
    // pulses over the reference's; a missed or spurious pulse moves it by one), in half-pulse
    // steps. The best start is then refined with the drift free; the better of the two fits is
    // kept.
    // Warm (accepted before, ModelTerm::warm): the structure fit refines the drift from its value.
    const bool refine = warm(ctx) && coef_.size() == 1;
    if (!refine) {
      coef_.assign(1, 0.0);
    }
    double ll = ctx.refitStructure();
    std::unique_ptr<StructureSnapshot> warm = ctx.saveStructure();
    std::vector<double> warmCoef = coef_;
    std::vector<double> starts;
    if (!refine && ctx.hasReference() && !ctx.referenceRpm().empty()) {
      double logged = 0.0;
      double expected = 0.0;
      for (std::size_t i = 0; i < ctx.counts().size(); ++i) {
        logged += static_cast<double>(ctx.counts()[i]);
        expected += std::fabs(ctx.referenceRpm()[i]) * ctx.pulsesPerRev() / 60.0 * ctx.tsSec();
      }
      if (expected > 1.0) {
        const double fromTotals = logged / expected - 1.0;
        for (int k = -4; k <= 4; ++k) {
          starts.push_back(fromTotals + 0.5 * k / expected);
        }
        // the half-pulse scan cannot resolve a log with little noise: there the optimum is as
        // narrow as the boundaries' fractional phases are dense (on 1 000 samples at P 36,
        // 300 rpm under 1 ppm, 0.01 pulse at the block's ends, against the scan's 28 ppm steps),
        // so the digital line's drift over the same range starts a trial of its own
        starts.push_back(digitalLineDrift(ctx, fromTotals - 2.0 / expected, fromTotals + 2.0 / expected));
      }
    }
    if (!starts.empty()) {
      double scanLl = -INFINITY;
      std::vector<double> bestCoef{0.0};
      clamped_ = true;
      for (double start : starts) {
        coef_.assign(1, std::clamp(start, -kMaxDrift, kMaxDrift));
        ctx.restartStructure();
        const double l = ctx.refitStructureQuick(1);
        if (l > scanLl) {
          scanLl = l;
          bestCoef = coef_;
        }
      }
      clamped_ = false;
      coef_ = bestCoef;
      ctx.restartStructure();
      const double scanned = ctx.refitStructure();
      if (scanned > ll) {
        ll = scanned;
      } else {
        ctx.restoreStructure(*warm);
        coef_ = warmCoef;
      }
    }
    ll = ctx.refitStructure();
    if (!coef_.empty() && std::fabs(coef_[0]) > kMaxDrift) {
      // An OBC clock off by more than 2 % is not a clock error: hold the bound and let the fit
      // show how little it explains (a gross rate mismatch is another effect).
      coef_[0] = coef_[0] > 0.0 ? kMaxDrift : -kMaxDrift;
      clamped_ = true;
      ll = ctx.refitStructure();
    }
    // standard error: the drift at which the log-likelihood has fallen by 1/2, the phase and the
    // other linear structure refitted at each trial (the drift and the phase trade off: with the
    // phase held, a log with little noise shows a half-width several times too small, and the
    // true drift falls outside it), found by doubling steps then bisection on each side
    const double best = coef_.empty() ? 0.0 : coef_[0];
    const std::unique_ptr<StructureSnapshot> fittedStructure = ctx.saveStructure();
    auto profileLl = [&](double eps) {
      coef_[0] = eps;
      ctx.restoreStructure(*fittedStructure);
      return ctx.refitStructureQuick(1);
    };
    const bool wasClamped = clamped_;
    clamped_ = true;  // the drift held at each trial
    double halfWidth = 0.0;
    for (int side = -1; side <= 1; side += 2) {
      double step = 1e-7;
      double inside = 0.0;
      double outside = 0.0;
      for (int i = 0; i < 40; ++i) {
        if (profileLl(best + side * step) < ll - 0.5) {
          outside = step;
          break;
        }
        inside = step;
        step *= 2.0;
      }
      if (outside == 0.0) {
        outside = inside;
      }
      for (int i = 0; i < kErrorBisections; ++i) {
        const double mid = 0.5 * (inside + outside);
        (profileLl(best + side * mid) < ll - 0.5 ? outside : inside) = mid;
      }
      halfWidth += 0.5 * outside;
    }
    clamped_ = wasClamped;
    ctx.restoreStructure(*fittedStructure);
    coef_[0] = best;
    ctx.logLikelihood();
    err_ = halfWidth;
    identifiable_ = ctx.hasReference();
  }
  int degreesOfFreedom(int) const override { return fixed_ ? 0 : 1; }
  std::vector<FittedParam> fitted(const FitContext&) const override {
    const double eps = coef_.empty() ? 0.0 : coef_[0];
    return {{"ppm", eps * 1e6, err_ >= 0.0 ? err_ * 1e6 : -1.0, "ppm"}};
  }
  std::string evidence(const FitContext& ctx) const override {
    std::ostringstream o;
    o.precision(4);
    const double ppm = fitted(ctx)[0].value;
    if (!identifiable_) {
      o << "without ref_rpm a clock error is the same as a slightly different speed (" << ppm << " ppm)";
      return o.str();
    }
    o << "against ref_rpm the wheel phase drifts steadily: the OBC's sampling period is off by " << ppm
      << " ppm (the counts average " << ppm << " ppm " << (ppm >= 0 ? "above" : "below") << " the reference)";
    return o.str();
  }

 private:
  std::vector<double> coef_;
  double err_ = -1.0;
  bool clamped_ = false;
  bool identifiable_ = true;
  std::unique_ptr<DriftBasis> basis_;
};

std::unique_ptr<ModelTerm> ClockDrift::makeTerm() const { return std::make_unique<ClockDriftTerm>(*this); }

}  // namespace

const Effect& clockDriftEffect() {
  static const ClockDrift e;
  return e;
}

}  // namespace rwtacho::effects
