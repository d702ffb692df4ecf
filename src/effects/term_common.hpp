// Shared by the effects' ModelTerm implementations (not a public header).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <math.h>  // lgamma_r
#include <memory>
#include <string>
#include <vector>

#include "effect_common.hpp"
#include "rwtacho/effects/model_term.hpp"
#include "rwtacho/numeric/optimize.hpp"

namespace rwtacho::effects {

/// ln Gamma(x) for x > 0. Not lgamma: it writes the global signgam, a data race when the
/// diagnosis fits candidates on several threads (found by ThreadSanitizer in
/// Analyze.ResultDoesNotDependOnTheNumberOfThreads); lgamma_r returns the sign instead.
inline double logGamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

/// ln k! = logGamma(k + 1.0) for k >= 0: for k below kLogFactorials from a table filled once (the
/// same values: logGamma of the same argument), beyond it logGamma itself. The count-only slip
/// channels' pmfs read it per slip (a binomial's two factorials, a Poisson's one).
inline constexpr std::int64_t kLogFactorials = 1 << 14;
inline double logFactorial(std::int64_t k) {
  static const std::vector<double> table = [] {
    std::vector<double> t(static_cast<std::size_t>(kLogFactorials));
    for (std::int64_t i = 0; i < kLogFactorials; ++i) {
      t[static_cast<std::size_t>(i)] = logGamma(static_cast<double>(i) + 1.0);
    }
    return t;
  }();
  return k < kLogFactorials ? table[static_cast<std::size_t>(k)] : logGamma(static_cast<double>(k) + 1.0);
}

/// A log-probability below which exp() gives +0: exp(x) is +0 for x < -745.14 (below half the
/// smallest subnormal, 2^-1075), and -750 leaves that margin for the rounding of a log-pmf of
/// a few thousand pulses (about 1e-12). A pmf that falls from its mode on (a binomial, a Poisson)
/// is +0 at every slip past one below this: those are not evaluated, the same values.
inline constexpr double kExpUnderflows = -750.0;

/// The terms (an exp each) the count-only slip channels' pmfs evaluated on this thread (the tests'
/// counter: tests/analysis/engine/test_count_slip_pmfs.cpp). One per thread, not one shared atomic:
/// the fit threads each count their own, with no cache line written by both on the pmfs' path.
inline std::size_t& slipPmfTerms() {
  thread_local std::size_t n = 0;
  return n;
}

/// The count-only channels' pmfs that fall from their mode on (a binomial, a Poisson): writes
/// out[i * step] = exp(logTerm(i)) for i = 0..last, but from the first i past `mode` whose log-term
/// is below kExpUnderflows on it writes +0 without evaluating the terms (exp() of that term and of
/// every later one is +0: the same values). Adds the terms it evaluated to slipPmfTerms().
template <class LogTerm>
inline void writeFallingPmf(int last, double mode, const LogTerm& logTerm, double* out, int step) {
  int i = 0;
  for (; i <= last; ++i) {
    const double lt = logTerm(i);
    if ((lt < kExpUnderflows) && (static_cast<double>(i) > mode)) {
      break;
    }
    out[static_cast<std::ptrdiff_t>(i) * step] = std::exp(lt);
  }
  slipPmfTerms() += static_cast<std::size_t>(std::min(i, last) + 1);
  for (; i <= last; ++i) {
    out[static_cast<std::ptrdiff_t>(i) * step] = 0.0;
  }
}

/// ln of the Binomial(n, p) probability of k.
inline double logBinomial(std::int64_t n, std::int64_t k, double p) {
  return logGamma(static_cast<double>(n) + 1.0) - logGamma(static_cast<double>(k) + 1.0) -
         logGamma(static_cast<double>(n - k) + 1.0) + static_cast<double>(k) * std::log(p) +
         static_cast<double>(n - k) * std::log1p(-p);
}

/// CRTP helper: effect() and clone() for a term type Derived of effect E.
template <typename Derived>
class TermBase : public ModelTerm {
 public:
  explicit TermBase(const Effect& e) : effect_(&e) {}
  const Effect& effect() const override { return *effect_; }
  std::unique_ptr<ModelTerm> clone() const override {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }

 private:
  const Effect* effect_;
};

/// Mean trajectory speed, pulse spacings per second.
inline double meanSpeed(const FitContext& ctx) {
  const auto& s = ctx.speed();
  double sum = 0.0;
  for (double v : s) {
    sum += std::fabs(v);
  }
  return s.empty() ? 0.0 : sum / static_cast<double>(s.size());
}

inline double maxSpeed(const FitContext& ctx) {
  double m = 0.0;
  for (double v : ctx.speed()) {
    m = std::max(m, std::fabs(v));
  }
  return m;
}

/// refineScalarLog(): grid points (odd: the middle one is the start) and golden-section steps.
inline constexpr int kRefineGrid = 5;
inline constexpr int kRefineGolden = 10;
/// ... and the factor either side of the start a warm term's scalar is refined over.
inline constexpr double kRefineFactor = 3.0;

/// Maximises the log-likelihood over log10(x) in [lo, hi] for a scalar parameter applied by
/// `set`, and returns the best x. The model's linear structure is refitted once at the best x.
/// `stderrOut` gets a standard error from where the log-likelihood falls by 0.5.
/// The search and its order: numeric::maximizeOverLog10(), here one point at a time.
inline double fitScalarLog(FitContext& ctx, const std::function<void(double)>& set, double lo, double hi,
                           double& stderrOut, int grid = 8, int golden = 12) {
  const std::function<double(double)> g = [&](double x) {
    set(x);
    return ctx.logLikelihood();
  };
  const numeric::LogMaximum best = numeric::maximizeOverLog10(g, numeric::oneAtATime(g), lo, hi, grid, golden);
  stderrOut = best.stdError;
  set(best.x);
  ctx.refitStructure();
  return best.x;
}

/// fitScalarLog() for a term `self` whose copy a fork of the context holds (FitContext::forkForEvaluation(),
/// `setOn(term, x)` sets x on `self` or on that copy): the same search (numeric::maximizeOverLog10())
/// with the evaluations that wait for none of the others two groups at a time, the second on the
/// fork, beside the first when a fit thread is free (runBeside()): the grid's two halves, the golden
/// search's first two points, the curvature's two. Each is the log-likelihood at a value on a
/// structure that none of them changes (logLikelihood() refits nothing once the structure is
/// fitted), so where it runs changes no result: the same x, error and structure as fitScalarLog(),
/// bit for bit. Without a fork (one fit thread): fitScalarLog() itself.
inline double fitScalarLogBeside(FitContext& ctx, ModelTerm& self, const std::function<void(ModelTerm&, double)>& setOn,
                                 double lo, double hi, double& stderrOut, int grid = 8, int golden = 12) {
  const std::function<void(double)> set = [&](double x) { setOn(self, x); };
  ModelTerm* copy = nullptr;
  const std::unique_ptr<FitContext> fork = ctx.forkForEvaluation(self, copy);
  if (fork == nullptr) {
    return fitScalarLog(ctx, set, lo, hi, stderrOut, grid, golden);
  }
  const std::function<double(double)> g = [&](double x) {
    set(x);
    return ctx.logLikelihood();
  };
  // the first group here, the second on the fork
  const numeric::EvalPair pair = [&](const numeric::Points& here, const numeric::Points& beside) {
    ctx.runBeside(
        [&] {
          for (int i = 0; i < here.n; ++i) {
            here.value[i] = g(here.x[i]);
          }
        },
        [&] {
          for (int i = 0; i < beside.n; ++i) {
            setOn(*copy, beside.x[i]);
            beside.value[i] = fork->logLikelihood();
          }
        });
  };
  const numeric::LogMaximum best = numeric::maximizeOverLog10(g, pair, lo, hi, grid, golden);
  stderrOut = best.stdError;
  set(best.x);
  ctx.refitStructure();
  return best.x;
}

/// The warm refinement of a scalar fitted before (ModelTerm::warm): fitScalarLog over
/// [x / factor, x * factor] (within [lo, hi]) on a grid that includes x itself, so the refined value
/// is never less likely than the start under the structure it starts from (before the structure
/// refit at the end, which keeps its start to its own tolerance). Returns false (nothing
/// set) when x is not inside [lo, hi], or when the best value lies at an edge of the narrow range
/// that is not an edge of [lo, hi] (the optimum moved further: the caller then searches in full).
inline bool refineScalarLog(FitContext& ctx, const std::function<void(double)>& set, double x, double factor, double lo,
                            double hi, double& value, double& stderrOut) {
  if (!(x > 0.0) || x < lo || x > hi) {
    return false;
  }
  const double a = std::max(lo, x / factor);
  const double b = std::min(hi, x * factor);
  if (!(a < b)) {
    return false;
  }
  double err = -1.0;
  const double v = fitScalarLog(ctx, set, a, b, err, kRefineGrid, kRefineGolden);
  const double edge = std::pow(factor, 0.02);  // within 2 % of the range (in log) of an edge
  if ((a > lo && v < a * edge) || (b < hi && v > b / edge)) {
    set(x);
    return false;
  }
  value = v;
  stderrOut = err;
  return true;
}

/// A jitter's sigma (seconds), fitted warm and from a cold start at a probe value. A jitter
/// changes how sharply the counts pin the phase: with whole-number counts per sample every
/// boundary sits at the same pulse phase, a few jitter crossings pull a sharp (jitter-free) fit
/// onto the pulse edge, and from there no small sigma helps. A cold start at sigma * v = 0.1
/// pulse spacing (v: pulse rate, 1/s), then the warm fit from there, finds the phase the jitter
/// implies. The better fit is kept (the warm one unless the cold one is more likely by 1e-9).
///
/// The two starts are independent when a restarted structure fit reads nothing of the first
/// start's (FitContext::forkForRestart()): the cold one then runs on a fork of the context, beside
/// the warm one when a thread is free, and the fork's structure is taken over when it wins. The
/// result is the one of the two starts one after the other, bit for bit. `setOn(term, x)` sets
/// sigma x on `term` (`self` or its copy in the fork).
inline double fitJitterSigma(FitContext& ctx, ModelTerm& self, const std::function<void(ModelTerm&, double)>& setOn,
                             double lo, double hi, double v, double& stderrOut) {
  constexpr double kColdStart = 0.1;  // sigma * v of the cold start, pulse spacings
  const double s0 = std::clamp(kColdStart / v, lo, hi);
  const std::function<void(double)> set = [&](double x) { setOn(self, x); };
  ModelTerm* copy = nullptr;
  const std::unique_ptr<FitContext> fork = ctx.forkForRestart(self, copy);
  if (fork == nullptr) {
    double best = fitScalarLog(ctx, set, lo, hi, stderrOut);
    double bestErr = stderrOut;
    const double bestLl = ctx.logLikelihood();
    std::unique_ptr<StructureSnapshot> snap = ctx.saveStructure();
    set(s0);
    ctx.restartStructure();
    ctx.refitStructureQuick(3);
    double err = -1.0;
    const double x = fitScalarLog(ctx, set, lo, hi, err);
    if (ctx.logLikelihood() > bestLl + 1e-9) {
      best = x;
      bestErr = err;
      snap = ctx.saveStructure();
    }
    ctx.restoreStructure(*snap);
    set(best);
    stderrOut = bestErr;
    return best;
  }
  struct Start {
    double x = 0.0;
    double err = -1.0;
    double ll = 0.0;
  } warm, cold;
  ctx.runBeside(
      [&] {
        warm.x = fitScalarLog(ctx, set, lo, hi, warm.err);
        warm.ll = ctx.logLikelihood();
      },
      [&] {
        const std::function<void(double)> setCopy = [&](double x) { setOn(*copy, x); };
        setCopy(s0);
        fork->restartStructure();
        fork->refitStructureQuick(3);
        cold.x = fitScalarLog(*fork, setCopy, lo, hi, cold.err);
        cold.ll = fork->logLikelihood();
      });
  const Start& best = cold.ll > warm.ll + 1e-9 ? cold : warm;
  if (&best == &cold) {
    ctx.adoptStructure(*fork);
  }
  set(best.x);
  stderrOut = best.err;
  return best.x;
}

/// A jitter term (sampling or edge jitter): one sigma in seconds, fixed by `sigma=` or fitted by
/// fitJitterSigma over [1e-4, min(0.25 Ts, 2 pulse periods)], and above that up to 0.25 Ts when the fit ends at its
/// edge (extendAboveRange). Derived supplies contribute() (which slot the sigma spreads) and evidence().
template <typename Derived>
class JitterTerm : public TermBase<Derived> {
 public:
  using TermBase<Derived>::TermBase;
  std::string setFixed(const Params& p) override {
    if (p.has("sigma")) {
      sigma_ = p.real("sigma", 0.0);
      this->fixed_ = true;
    }
    return "";
  }
  void fit(FitContext& ctx) override {
    const double v = maxSpeed(ctx);
    if (v <= 0.0) {
      sigma_ = 0.0;
      return;
    }
    const double top = 0.25 * ctx.tsSec();
    const double hi = std::min(top, 2.0 / v);
    // a sigma fitted above the first search's range (extendAboveRange) is refined within [lo, top]
    const bool above = aboveRange_ && sigma_ > hi;
    if (this->warm(ctx) &&
        refineScalarLog(
            ctx, [this](double x) { sigma_ = x; }, sigma_, kRefineFactor, 1e-4 / v, above ? top : hi, sigma_, err_)) {
      if (above) {
        aboveRange_ = sigma_ > hi;  // refined where it was: no search from the range's edge again
      } else {
        extendAboveRange(ctx, hi, top);
      }
      return;
    }
    sigma_ = fitJitterSigma(
        ctx, *this, [](ModelTerm& t, double x) { static_cast<JitterTerm&>(t).sigma_ = x; }, 1e-4 / v, hi, v, err_);
    extendAboveRange(ctx, hi, top);
  }
  int degreesOfFreedom(int) const override { return this->fixed_ ? 0 : 1; }
  std::vector<FittedParam> fitted(const FitContext& ctx) const override {
    const double degPerSec = meanSpeed(ctx) * 360.0 / ctx.pulsesPerRev();
    return {{"sigma", sigma_, err_, "s"}, {"sigma_angle", sigma_ * degPerSec, err_ * degPerSec, "deg"}};
  }

 protected:
  double sigma_ = 0.0;
  double err_ = -1.0;

 private:
  /// The search's range ends at two pulse periods (a boundary spread over two pulse spacings),
  /// but a sampling jitter is a time error of the instants, of any size up to `top` (a quarter of
  /// Ts) whatever the pulse rate (issue 13: 1 ms at 3600 pulses/s is 3.6 spacings). When the fit
  /// ends at the range's upper edge (within 1 %, more than the golden search's last bracket), the
  /// search goes on above it in steps of a factor kRefineFactor^2, each from the edge reached, and
  /// the result is kept only if more likely than the edge; nothing changes for a fit inside the range.
  void extendAboveRange(FitContext& ctx, double hi, double top) {
    constexpr double kAtEdge = 1.01;
    aboveRange_ = false;
    if (!Derived::kSearchAboveTwoSpacings || !(hi < top) || sigma_ * kAtEdge < hi) {
      return;
    }
    const double startSigma = sigma_;
    const double startErr = err_;
    const double startLl = ctx.logLikelihood();
    std::unique_ptr<StructureSnapshot> snap = ctx.saveStructure();
    double a = hi;
    for (int k = 0; k < 8; ++k) {
      const double b = std::min(top, a * kRefineFactor * kRefineFactor);
      double err = -1.0;
      sigma_ = fitScalarLog(
          ctx, [this](double x) { sigma_ = x; }, a, b, err, kRefineGrid, kRefineGolden);
      err_ = err;
      if (!(b < top) || sigma_ * kAtEdge < b) {
        break;
      }
      a = b;
    }
    if (ctx.logLikelihood() > startLl) {
      aboveRange_ = sigma_ > hi;
      return;
    }
    ctx.restoreStructure(*snap);
    sigma_ = startSigma;
    err_ = startErr;
  }

  bool aboveRange_ = false;
};

}  // namespace rwtacho::effects
