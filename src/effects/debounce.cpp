// debounce: the tacho input's filter ignores an edge closer than min_spacing after the last
// accepted edge. Forward model: an edge stage with that dead time (last on the line). Analysis:
// the same dead time walked along the engine's trajectory (DeadTimeFilter, ModelSlots::edgeFilter);
// the dead time and the lead are fitted.
#include "debounce.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>

#include "term_common.hpp"

namespace rwtacho::effects {

namespace {
constexpr double kMaxPulsesPerSampleWalk = 1e6;  // a trajectory this fast is broken: do not walk it
constexpr double kDebounceFastMargin = 1e-9;     // DeadTimeFilter::accept()'s exact fast path: relative margin
constexpr double kDebounceFastMarginSec = 1e-9;  // ... and absolute (rounding of times up to 1e6 s)
// A gap (lost samples) of at most this many pulse spacings is walked pulse by pulse like a sample;
// a longer one resumes as if every pulse in it passed. A bound on the walk's cost (a gap of hours
// at 3600 pulses/s), and far beyond what the filter's state can be followed over: which pulses a
// dead time longer than the spacing keeps (odd or even ones) flips with any trajectory error of
// one spacing, which a fitted trajectory accumulates long before 1e5 spacings.
constexpr double kMaxGapPulsesWalked = 1e5;
// the coarse dead times: one in each class of k - 1 to k spacings (one evenly spaced pulse in k kept)
constexpr int kDebounceClasses = 6;
// deadTimeMostAccepted(): the times' margin, relative to 1 s plus the times (the filter's te and its
// differences are rounded to a few ulps of the times, 2.2e-16 of them; this is thousands of ulps)
constexpr double kMostAcceptedSlack = 1e-12;
// fit(): a class whose bound lies below the best class's likelihood by more than this (relative to
// 1 + |that likelihood|) is not started: far above the rounding of the forward pass's sums and of
// the bound's own, so no class that could win is skipped
constexpr double kClassBoundMargin = 1e-9;
std::atomic<std::size_t> gClassColdStarts{0};
std::atomic<std::size_t> gClassesRuledOut{0};
std::atomic<bool> gClassBound{true};
}  // namespace

std::int64_t deadTimeMostAccepted(double t0Sec, double t1Sec, double tauSec) {
  const double slack = kMostAcceptedSlack * (1.0 + std::fabs(t0Sec) + std::fabs(t1Sec));
  const double dt = std::fabs(t1Sec - t0Sec) + 2.0 * slack;
  const double step = tauSec - slack;
  if (!(step > 0.0) || !(dt / step < 1e15)) {
    return std::numeric_limits<std::int64_t>::max();
  }
  return static_cast<std::int64_t>(std::floor(dt / step)) + 1;
}

double deadTimeLikelihoodBound(FitContext& ctx, double tauSec) {
  return ctx.logLikelihoodBoundForAccepted(
      [tauSec](double t0, double t1) { return deadTimeMostAccepted(t0, t1, tauSec); });
}

std::size_t debounceClassColdStarts() { return gClassColdStarts.load(); }
std::size_t debounceClassesRuledOut() { return gClassesRuledOut.load(); }
void setDebounceClassBound(bool on) { gClassBound = on; }

// The walk in one class (exact), evenly spaced pulses (pos(j) = j): when every sample's spacing
// in time s_b = (t_b - t_b-1) / (u_b - u_b-1) lies in [sMin, sMax] with m sMin > tau + c and
// (m - 1) sMax < tau - c for one whole m (c: the jump's margin, far above the rounding of the
// pulse times), the time from an accepted pulse to the pulse i after it is a sum of i steps of
// s_b, at least i sMin and at most i sMax: the m-th passes and none before it does, in whichever
// samples they lie, so after the first accepted pulse j0 the filter accepts j0 + m, j0 + 2m, ...
// to the end of the log, the pulses the step-by-step walk accepts (each of its decisions is one
// of these, by the same margins). j0 is found as the walk finds it: the first pulse, in order,
// whose time in its own sample is the dead time after lastT. False (nothing written) when the
// trajectory does not stay in one class, has a gap, or no pulse passes: the caller then walks.
bool DeadTimeFilter::oneClassWalk(const EdgeFilterContext& c, double lastT, std::int64_t j, std::int64_t count,
                                  std::vector<std::int64_t>& accepted, std::vector<std::int64_t>& before) const {
  const double tau = tau_;
  const std::size_t B = c.boundaries;
  if (B < 2 || !(tau > 0.0)) {
    return false;
  }
  double sMin = std::numeric_limits<double>::infinity();
  double sMax = 0.0;
  for (std::size_t b = 1; b < B; ++b) {
    const double du = c.u[b] - c.u[b - 1];
    if (c.segmentStart[b] != 0 || !(du > 0.0) || !(du < kMaxPulsesPerSampleWalk)) {
      return false;
    }
    const double s = (c.tSec[b] - c.tSec[b - 1]) / du;
    sMin = std::min(sMin, s);
    sMax = std::max(sMax, s);
  }
  const double gapClear = tau * kDebounceFastMargin + kDebounceFastMarginSec;
  const double mReal = std::floor(tau / sMin) + 1.0;
  if (!(mReal >= 1.0 && mReal < 1e9 && mReal * sMin > tau + gapClear &&
        (mReal == 1.0 || (mReal - 1.0) * sMax < tau - gapClear))) {
    return false;
  }
  const auto m = static_cast<std::int64_t>(mReal);
  const auto index = [](double u) {
    return PulseGeometry::lastAtOrBelow(u, [](std::int64_t jj) { return static_cast<double>(jj); });
  };
  // the first accepted pulse: each pulse timed in its own sample, as the walk times it
  std::int64_t j0 = -1;
  for (std::size_t b = 1; b < B && j0 < 0; ++b) {
    const double u0 = c.u[b - 1];
    const double u1 = c.u[b];
    const double t0 = c.tSec[b - 1];
    const double t1 = c.tSec[b];
    for (; static_cast<double>(j) <= u1; ++j) {
      ++timed_;
      if (t0 + (static_cast<double>(j) - u0) / (u1 - u0) * (t1 - t0) - lastT >= tau) {
        j0 = j;
        break;
      }
    }
  }
  if (j0 < 0) {
    return false;
  }
  const std::int64_t last = index(c.u[B - 1]);
  if (!c.countsOnly) {
    const std::int64_t n = (last - j0) / m + 1;
    const std::size_t old = accepted.size();
    accepted.resize(old + static_cast<std::size_t>(n));
    std::int64_t* out = accepted.data() + old;
    for (std::int64_t i = 0; i < n; ++i) {
      out[i] = j0 + i * m;
    }
  }
  before[0] = count - 1;
  for (std::size_t b = 1; b < B; ++b) {
    const std::int64_t at = index(c.u[b]);
    before[b] = count - 1 + (at >= j0 ? (at - j0) / m + 1 : 0);
  }
  return true;
}

bool DeadTimeFilter::accept(const EdgeFilterContext& c, std::vector<std::int64_t>& accepted,
                            std::vector<std::int64_t>& before, std::int64_t& base) const {
  const PulseGeometry& g = c.pulses;
  const double tau = tau_;
  timed_ = 0;
  before.assign(c.boundaries, 0);
  // the shortest distance between neighbouring pulses, in spacings (for the fast path below)
  double minGap = std::numeric_limits<double>::infinity();
  for (int k = 0; k < g.P; ++k) {
    minGap = std::min(minGap, g.pos(k + 1) - g.pos(k));
  }
  // every pulse one spacing after the last (no offsets): the accepted ones of a sample are a
  // progression once the first is known (the jump below)
  bool evenPulses = true;
  for (int k = 0; k < g.P; ++k) {
    evenPulses = evenPulses && (*g.d)[static_cast<std::size_t>(k)] == 0.0;
  }
  std::int64_t acceptedCount = 0;  // accepted edges so far (index of the last one = count - 1)
  // pulse j's position and A(u) (PulseGeometry::pos, index): with evenly spaced pulses pos(j) is
  // j itself (j + 0.0, the same double), found without the division j mod P, which the walk
  // otherwise does a few times a sample; index() PulseGeometry's search over those positions
  const auto pos = [&](std::int64_t jj) { return evenPulses ? static_cast<double>(jj) : g.pos(jj); };
  const auto index = [&](double u) { return PulseGeometry::lastAtOrBelow(u, pos); };
  // A score reads only the counts per boundary (c.countsOnly): the accepted pulses are then counted,
  // not listed, and a sample of evenly spaced pulses costs a few steps however many it holds.
  const bool listing = !c.countsOnly;
  // pulses from .. to - 1 accepted (none when to <= from)
  const auto acceptRun = [&](std::int64_t from, std::int64_t to) {
    if (to <= from) {
      return;
    }
    acceptedCount += to - from;
    if (listing) {
      const std::size_t old = accepted.size();
      accepted.resize(old + static_cast<std::size_t>(to - from));
      std::int64_t* out = accepted.data() + old;
      for (std::int64_t i = 0; i < to - from; ++i) {
        out[i] = from + i;
      }
    }
  };
  // Which pulses a dead time accepts depends on when the last one before the log was accepted
  // (at twice the pulse rate it keeps every other pulse: odd or even ones); the term fits it.
  double lastT = c.tSec[0] - std::max(0.0, lead_);
  std::int64_t j = index(c.u[0]) + 1;  // next pulse to pass
  // the count before the first boundary: as if every earlier pulse had been accepted
  acceptedCount = index(c.u[0]) + 1;
  base = acceptedCount;
  if (evenPulses && oneClassWalk(c, lastT, j, acceptedCount, accepted, before)) {
    return true;
  }
  for (std::size_t b = 0; b < c.boundaries; ++b) {
    if (b > 0) {
      const double u0 = c.u[b - 1];
      const double u1 = c.u[b];
      const double t0 = c.tSec[b - 1];
      const double t1 = c.tSec[b];
      // a trajectory this far off in one sample (or not finite across a gap) is a failed fit: no
      // debounce model on it
      const double walkLimit =
          c.segmentStart[b] != 0 ? std::numeric_limits<double>::infinity() : kMaxPulsesPerSampleWalk;
      if (!(std::fabs(u1 - u0) < walkLimit)) {
        return false;
      }
      // A gap (lost samples) is walked like a sample: the logging lost samples, the filter kept
      // running on the wheel's continuous trajectory, so which pulses it accepts after the gap
      // carries across. A gap too long to walk resumes as if every pulse in it passed.
      if (c.segmentStart[b] != 0 && !(u1 - u0 <= kMaxGapPulsesWalked)) {
        const std::int64_t jj = index(u1) + 1;
        acceptRun(j, jj);
        j = std::max(j, jj);
      } else if (u1 > u0) {
        // Fast path, exact: when the first pulse of the sample comes at least the dead time after
        // the last accepted one and no two pulses in it are closer than the dead time (with a
        // relative margin far above rounding), the filter accepts every pulse of the sample.
        const double secPerSpacing = (t1 - t0) / (u1 - u0);
        const double clear = tau * (1.0 + kDebounceFastMargin) + kDebounceFastMarginSec;
        if (pos(j) <= u1 && minGap * secPerSpacing > clear && t0 + (pos(j) - u0) * secPerSpacing - lastT > clear) {
          const std::int64_t last = index(u1);
          acceptRun(j, last + 1);
          j = std::max(j, last + 1);
          lastT = t0 + (pos(last) - u0) / (u1 - u0) * (t1 - t0);
        }
        // from one accepted pulse to the next. Exact: the time of pulse j, te(j) = t0 + (pos(j) -
        // u0) / (u1 - u0) (t1 - t0), is nondecreasing in j when the pulse positions are increasing (minGap >
        // 0; every rounding step is monotone), so whether a pulse passes, te(j) - lastT >= tau, is
        // false up to the first pulse that passes and true after: that pulse is found from an
        // estimate (where lastT + tau falls) and checked against both neighbours, the same pulse as
        // timing each one in turn. The pulses timed: about two per accepted one, not every pulse
        // (at 3600 pulses/s and a dead time of k spacings, a k-th of them; issue 13), and with evenly
        // spaced pulses a few per sample.
        const auto teOf = [&](double pj) { return t0 + (pj - u0) / (u1 - u0) * (t1 - t0); };
        const auto passes = [&](std::int64_t jj) {
          ++timed_;
          return teOf(pos(jj)) - lastT >= tau;
        };
        if (minGap > 0.0) {
          const double uPerSec = (u1 - u0) / (t1 - t0);
          while (pos(j) <= u1) {
            // the estimate: the first pulse after where lastT + tau falls (the sample's end at most)
            const double uStar = u0 + (lastT + tau - t0) * uPerSec;
            std::int64_t jn = std::max(j, (uStar < u1 ? index(uStar) : index(u1)) + 1);
            if (jn > j && passes(jn - 1)) {
              do {
                --jn;
              } while (jn > j && passes(jn - 1));
            } else {
              while (pos(jn) <= u1 && !passes(jn)) {
                ++jn;
              }
            }
            if (!(pos(jn) <= u1)) {
              j = jn;  // no pulse left in the sample passes: jn is the first one after it
              break;
            }
            lastT = teOf(pos(jn));
            if (listing) {
              accepted.push_back(jn);
            }
            ++acceptedCount;
            if (evenPulses) {
              // evenly spaced pulses, s seconds apart in this sample: after jn the filter keeps
              // every m-th pulse, m = ceil(tau / s), when m s and (m - 1) s are clear of tau by
              // the fast path's margins (far above the rounding of te and of the differences)
              const double s = (t1 - t0) / (u1 - u0);
              const double mReal = std::ceil(tau / s);
              const double gapClear = tau * kDebounceFastMargin + kDebounceFastMarginSec;
              if (mReal >= 1.0 && mReal < 1e9 && mReal * s > tau + gapClear && (mReal - 1.0) * s < tau - gapClear) {
                const auto step = static_cast<std::int64_t>(mReal);
                const std::int64_t n = std::max<std::int64_t>(0, (index(u1) - jn) / step);
                if (listing) {
                  const std::size_t old = accepted.size();
                  accepted.resize(old + static_cast<std::size_t>(n));
                  std::int64_t* out = accepted.data() + old;
                  for (std::int64_t i = 0; i < n; ++i) {
                    out[i] = jn + (i + 1) * step;
                  }
                }
                acceptedCount += n;
                jn += n * step;
                lastT = teOf(pos(jn));
              }
            }
            j = jn + 1;
          }
        } else {
          // pulse positions out of order (offsets beyond half a spacing): every pulse in turn,
          // pos(j) with j mod P kept incrementally (no division per pulse)
          std::int64_t k = j % g.P;
          k += k < 0 ? g.P : 0;
          const double* offs = g.d->data();
          for (double pj = static_cast<double>(j) + offs[k]; pj <= u1;) {
            ++timed_;
            const double te = teOf(pj);
            if (te - lastT >= tau) {
              lastT = te;
              if (listing) {
                accepted.push_back(j);
              }
              ++acceptedCount;
            }
            ++j;
            k = k + 1 == g.P ? 0 : k + 1;
            pj = static_cast<double>(j) + offs[k];
          }
        }
      }
    }
    before[b] = acceptedCount - 1;
  }
  return true;
}

namespace {

class DebounceStage final : public EdgeStage {
 public:
  DebounceStage(EdgeSink* next, double minSpacing) : EdgeStage(next), tau_(minSpacing) {}
  void accept(const Edge& e) override {
    if (e.tSec - last_ >= tau_) {
      last_ = e.tSec;
      next_->accept(e);
    }
  }

 private:
  double tau_;
  double last_ = -INFINITY;
};

class Debounce final : public Effect {
 public:
  std::string name() const override { return "debounce"; }
  std::string summary() const override {
    return "the tacho input's debounce filter: an edge closer than min_spacing after the last accepted edge is "
           "merged into it (ignored)";
  }
  std::string signature() const override {
    return "counts saturate near Ts/min_spacing at high speed (the pulse spacing in time falls below "
           "min_spacing); with misplaced pulses, the closest pairs are lost first";
  }
  std::vector<ParamSpec> params() const override {
    return {{"min_spacing", "s", "shortest accepted time between edges", ParamKind::Real, 0.0, 1.0, ""}};
  }
  std::string checkForSimulation(const Params& p, const SimSetup&) const override {
    return p.has("min_spacing") ? "" : "debounce: needs min_spacing=SECONDS";
  }
  std::unique_ptr<EdgeStage> makeEdgeStage(const Params& p, const SimSetup&, Rng*, EdgeSink* next) const override {
    return std::make_unique<DebounceStage>(next, p.real("min_spacing", 0.0));
  }
  bool actsOnEdges() const override { return true; }
  int edgeStageOrder() const override { return 40; }
  std::unique_ptr<ModelTerm> makeTerm() const override;
};

class DebounceTerm final : public TermBase<DebounceTerm> {
 public:
  using TermBase::TermBase;
  std::string setFixed(const Params& p) override {
    if (p.has("min_spacing")) {
      tau_ = p.real("min_spacing", 0.0);
      tauFixed_ = true;  // the lead (which pulses the filter keeps) is still fitted
    }
    return "";
  }
  void contribute(ModelSlots& s) override {
    filter_ = DeadTimeFilter(tau_, lead_);
    if (tau_ > 0.0) {
      s.edgeFilter = &filter_;  // no dead time: every edge passes, no filter
    }
  }
  void fit(FitContext& ctx) override {
    const double v = maxSpeed(ctx);
    if (v <= 0.0) {
      tau_ = 0.0;
      return;
    }
    if (tauFixed_) {
      fitLead(ctx);
      return;
    }
    const double spacing = 1.0 / v;  // shortest time between nominal pulses
    // A dead time shorter than half the nominal spacing merges nothing (a pulse would have to
    // be misplaced by more than half a spacing, beyond the paper's precondition theta_e <=
    // 180/P), so the coarse grid starts there. A dead time between k - 1 and k spacings keeps
    // one evenly spaced pulse in k, and a value of another class predicts other counts
    // altogether (every sample off by a third or more), so the grid holds one value in each
    // class, its middle: k - 0.5 spacings for k = 1 .. kDebounceClasses (up to 6 spacings, as
    // before; a geometric grid of 5 values from 0.5 to 6 spacings missed the classes 3, 5 and 6:
    // a dead time of 2.25 spacings was refined from class 2 to 2.02 spacings, not explained).
    // A dead time changes which pulses are counted at all: each coarse value is fitted from a
    // cold start (the current trajectory made sense of the merged counts some other way); the
    // time since the last edge accepted before the log (which of every other pulse, every
    // third, ... the filter keeps) is then chosen warm, at the best dead time, among three leads.
    // A class whose likelihood cannot reach the best class's is not started: its bound over every
    // trajectory (deadTimeLikelihoodBound(): a sample accepts at most floor(Ts / tau) + 1 edges, so
    // under a dead time of k >= 2 spacings every path pays a slip or the emission floor in nearly every
    // sample) below the best likelihood by more than the rounding margin. Exact: the class's fit
    // would have ended below the best one, so the best class and everything after are the same.
    double bestLl = -INFINITY;
    double best = spacing;
    std::unique_ptr<StructureSnapshot> bestFit;
    for (int k = 1; k <= kDebounceClasses; ++k) {
      const double tau = (k - 0.5) * spacing;
      tau_ = tau;
      lead_ = 0.5 * tau;
      if (bestFit && gClassBound &&
          deadTimeLikelihoodBound(ctx, tau) + kClassBoundMargin * (1.0 + std::fabs(bestLl)) < bestLl) {
        ++gClassesRuledOut;
        continue;
      }
      ++gClassColdStarts;
      ctx.restartStructure();
      const double ll = ctx.refitStructureQuick(4);
      if (ll > bestLl) {
        bestLl = ll;
        best = tau;
        bestFit = ctx.saveStructure();
      }
    }
    tau_ = best;
    lead_ = 0.5 * best;
    ctx.restoreStructure(*bestFit);
    ctx.refitStructure();
    fitLead(ctx);
    tau_ = fitScalarLog(
        ctx, [this](double x) { tau_ = x; }, best / 1.6, best * 1.6, err_, 6, 10);
  }
  // every coarse dead time starts cold (a fixed one refines the lead from the fit it is given)
  bool fitStartsCold() const override { return !fixed_ && !tauFixed_; }
  int degreesOfFreedom(int) const override { return fixed_ || tauFixed_ ? 0 : 1; }
  std::vector<FittedParam> fitted(const FitContext&) const override {
    return {{"min_spacing", tau_, err_, "s"}, {"lead", lead_, -1.0, "s"}};
  }
  std::string evidence(const FitContext& ctx) const override {
    std::ostringstream o;
    o.precision(3);
    o << "the counts fall short of the pulses the wheel passes where pulses come closer than " << tau_
      << " s (saturation near Ts/min_spacing = " << ctx.tsSec() / std::max(tau_, 1e-12)
      << " per sample): the input's debounce filter merges them";
    return o.str();
  }

 private:
  /// The time since the last edge accepted before the log, among three fractions of the dead
  /// time, each from a cold start (it decides which pulses are counted); the best fit is kept.
  void fitLead(FitContext& ctx) {
    double bestLl = ctx.refitStructure();
    double bestLead = lead_;
    std::unique_ptr<StructureSnapshot> bestFit = ctx.saveStructure();
    for (int j = 0; j < 3; ++j) {
      lead_ = tau_ * (0.1 + 0.4 * j);
      ctx.restartStructure();
      const double ll = ctx.refitStructure();
      if (ll > bestLl) {
        bestLl = ll;
        bestLead = lead_;
        bestFit = ctx.saveStructure();
      }
    }
    lead_ = bestLead;
    ctx.restoreStructure(*bestFit);
  }

  double tau_ = 0.0;
  double lead_ = 0.0;
  double err_ = -1.0;
  bool tauFixed_ = false;
  DeadTimeFilter filter_;  // what contribute() hands the engine
};

}  // namespace

std::unique_ptr<ModelTerm> Debounce::makeTerm() const { return std::make_unique<DebounceTerm>(*this); }

const Effect& debounceEffect() {
  static const Debounce e;
  return e;
}

}  // namespace rwtacho::effects
