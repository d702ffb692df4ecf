// The analysis side of an effect: a ModelTerm holds the effect's parameters as fitted to a count
// log, tells the analysis engine how the effect changes the prediction (ModelSlots), and fits
// itself (FitContext). The engine (src/analysis/engine.cpp and its parts) knows nothing about individual
// effects: everything an effect does to the model goes through these slots.
//
// How the engine predicts a count log (docs/analysis.md has the derivation):
//   u_n      wheel angle at sample boundary n, in pulse spacings (pulse j sits at j + d_(j mod P)):
//            u_n = base_n + sum_i coef_i b_i(n) (linear trajectory bases: acceleration, ripple,
//            clock drift, any new effect);
//   A_n      the true number of pulses passed by boundary n; its distribution given u_n is the
//            emission (deterministic, or spread by boundary jitter);
//   c_n      the logged count = A_n - A_(n-1) minus missed plus spurious pulses (slip channels,
//            which may depend on which pulses A_(n-1)+1..A_n pass and on the counts before n),
//            through the counter (counter width).
// Each of these is a slot an effect fills with its own piece (ModelSlots, and the table in
// docs/analysis.md): trajectory bases, the pulse placement or fixed offsets, the boundary jitter,
// the slip channels, the edge filter (a debounce's dead time) and the counter model. The effect's
// file holds the piece's code; the engine calls it and never asks which effect it is.
// The likelihood of the whole log is computed exactly by a forward pass over the slip state.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "rwtacho/effects/params.hpp"

namespace rwtacho::effects {

class Effect;
class ModelTerm;

/// What a basis function sees at sample boundary n (all arrays have N+1 entries, n = 0..N).
struct BasisContext {
  std::size_t boundaries = 0;            ///< N + 1
  const double* tSec = nullptr;          ///< nominal time of boundary n (t_0 = t_1 - Ts)
  const double* uBase = nullptr;         ///< current base trajectory (without the linear terms), pulse spacings
  const double* speed = nullptr;         ///< current trajectory speed, pulse spacings per second
  const double* nominalSpeed = nullptr;  ///< fixed during a fit: |ref_rpm| in spacings/s, or the log's
                                         ///< mean count rate without a reference
  int pulsesPerRev = 0;
  double tsSec = 0.0;
};

/// Linear trajectory terms: u_n += sum_i coef_i * b_i(n). Sparse: each boundary touches at most
/// maxNonZero() of the size() functions.
class TrajectoryBasis {
 public:
  virtual ~TrajectoryBasis() = default;
  virtual int size() const = 0;
  virtual int maxNonZero() const = 0;
  /// Called once before each pass over the boundaries (for bases that need the whole log, such
  /// as integrals); the default does nothing.
  virtual void prepare(const BasisContext& /*ctx*/) const {}
  /// Writes up to maxNonZero() (index, value) pairs for boundary n; returns how many.
  virtual int eval(const BasisContext& ctx, std::size_t n, int* index, double* value) const = 0;
};

/// Which pulses pass in one sample and what came before it: what a slip channel may depend on
/// beyond the number of pulses (SlipChannel::deltaPmfAt).
struct SlipSample {
  std::size_t sample = 0;                ///< n: the sample's index in the log
  double tSec = 0.0;                     ///< the sample's nominal end time, s
  std::int64_t firstPulse = 0;           ///< index j of the first pulse that passes in it; pulse j is pulse
                                         ///< j mod P of the wheel, the index LOCATE reports
  std::int64_t truePulses = 0;           ///< how many pass: pulses firstPulse .. firstPulse + truePulses - 1
  int pulsesPerRev = 0;                  ///< P
  double tsSec = 0.0;                    ///< Ts
  const std::int64_t* counts = nullptr;  ///< the logged counts of samples 0..n-1 (the sample's history;
                                         ///< after the counter model); counts[n] and later are not visible
};

/// What a slip channel's distribution depends on, so the engine knows what it may cache.
enum class SlipScope {
  Count,  ///< only the number of pulses that pass (deltaPmf): missed_pulses, spurious_pulses
  Pulse,  ///< also which pulses pass, through firstPulse mod P (a magnet that double-counts)
  Sample  ///< anything in SlipSample: the sample's time, index or history (a latch that freezes)
};

/// A count-noise channel: what happens between the pulses passing and the count being logged.
/// deltaPmf gives the distribution of delta = (true pulses) - (logged count) for a sample in
/// which `truePulses` pulses passed: delta >= 0 for lost pulses, < 0 for extra ones. Several
/// channels combine by convolution in the engine.
class SlipChannel {
 public:
  virtual ~SlipChannel() = default;
  /// Writes pmf[delta + halfWidth] for delta = -halfWidth..halfWidth (mass beyond is dropped).
  /// For a channel of scope Pulse or Sample: the distribution averaged over where the pulses
  /// fall (the engine sizes and centres its window of states with it; the report's exposure).
  virtual void deltaPmf(std::int64_t truePulses, double tsSec, int halfWidth, double* pmf) const = 0;
  /// A bound on the spread of delta for `truePulses` pulses, so the engine sizes its window.
  /// For scope Pulse or Sample it must bound every sample's spread, not only the average's.
  virtual double deltaSpread(std::int64_t truePulses, double tsSec) const = 0;
  /// What the distribution depends on (the trait the engine reads; Count unless overridden).
  virtual SlipScope scope() const { return SlipScope::Count; }
  /// For scope Count: false when deltaPmf does not depend on truePulses either (a Poisson of extra
  /// pulses: spurious_pulses), so that the engine computes and keeps one pmf for every true count.
  virtual bool dependsOnCount() const { return true; }
  /// The distribution of delta in one sample, for scope Pulse or Sample (the engine calls it
  /// with the pulses of each path it weighs); same layout as deltaPmf, which it defaults to.
  virtual void deltaPmfAt(const SlipSample& s, int halfWidth, double* pmf) const {
    deltaPmf(s.truePulses, s.tsSec, halfWidth, pmf);
  }
  /// For scope Sample: a small class k (0 <= k < kMaxHistoryClass) such that deltaPmfAt depends on
  /// the sample only through truePulses and k (e.g. how many zeros were logged just before), not
  /// on firstPulse; the engine then caches the tables by it instead of building them per sample
  /// and path. Called with firstPulse and truePulses unset. -1 (the default): not cacheable.
  virtual int historyClass(const SlipSample& /*s*/) const { return -1; }
  static constexpr int kMaxHistoryClass = 64;
};

/// Where the pulses sit on the wheel: pulse j at j + d_(j mod P) pulse spacings (d: the P offsets,
/// ModelSlots::fixedOffsets or the placement's fit; all 0 on a uniform wheel).
struct PulseGeometry {
  const std::vector<double>* d;
  int P;
  double pos(std::int64_t j) const {
    std::int64_t k = j % P;
    k += k < 0 ? P : 0;
    return static_cast<double>(j) + (*d)[static_cast<std::size_t>(k)];
  }
  /// A(u): the last pulse index with pos(j) <= u.
  std::int64_t index(double u) const {
    return lastAtOrBelow(u, [this](std::int64_t j) { return pos(j); });
  }
  /// A(u) for pulse positions `at(j)` within two spacings of j (as pos is, |d| < 1): the search
  /// index() runs, for a caller that finds the positions more cheaply (a filter that knows every
  /// offset is 0).
  template <class At>
  static std::int64_t lastAtOrBelow(double u, const At& at) {
    auto j = static_cast<std::int64_t>(std::floor(u)) + 2;
    for (int i = 0; i < 6 && at(j) > u; ++i) {
      --j;
    }
    return j;
  }
};

/// What an input filter sees: the current trajectory at the sample boundaries b = 0..N.
struct EdgeFilterContext {
  std::size_t boundaries = 0;          ///< N + 1
  const double* tSec = nullptr;        ///< nominal time of boundary b
  const double* u = nullptr;           ///< the wheel angle at boundary b, pulse spacings
  const char* segmentStart = nullptr;  ///< 1 where boundary b starts a segment (the log's start, after a gap)
  PulseGeometry pulses;
  /// The caller reads only `before` and `base` (a trajectory's score): the filter may leave
  /// `accepted` empty, and its cost per sample then need not grow with the pulses in it.
  bool countsOnly = false;
};

/// A filter between the wheel's pulses and the counter that accepts some edges and drops others
/// (a debounce's dead time). With one in the model (ModelSlots::edgeFilter) the engine counts the
/// accepted edges: its path, brackets and emission are in accepted edges, not pulses.
class EdgeFilter {
 public:
  virtual ~EdgeFilter() = default;
  /// Walks the pulses along ctx's trajectory. Sets `base` to the number of edges accepted before
  /// the first boundary (every earlier pulse counted as accepted: pulse index A(u_0) + 1), appends
  /// the accepted pulse indices (increasing) to `accepted`, and sets `before[b]` (N + 1 entries)
  /// to the number accepted by boundary b minus one. Returns false when the trajectory cannot be
  /// walked (a failed fit): the engine then counts the pulses as they pass.
  virtual bool accept(const EdgeFilterContext& ctx, std::vector<std::int64_t>& accepted,
                      std::vector<std::int64_t>& before, std::int64_t& base) const = 0;
};

/// The counter between the accepted edges and the log (a narrow counter that wraps). With one in
/// the model (ModelSlots::counter) the engine unwraps each logged count against what it expects.
class CounterModel {
 public:
  virtual ~CounterModel() = default;
  /// The sample's count before the counter, from what was logged and what the model expects
  /// there (the trajectory's pulses, the reference's, or the previous unwrapped count).
  virtual std::int64_t unwrap(std::int64_t logged, double expected) const = 0;
  /// What the counter logs of an expected count (the prediction the report shows).
  virtual double wrap(double expected) const = 0;
};

/// Each pulse's brackets from the most likely path, for k = 0..P-1: d_k <= every value of up[k]
/// (u_b - j for the pulse j passed by boundary b) and d_k > every value of dn[k] (u_b - j for the
/// next pulse j).
struct OffsetBrackets {
  std::vector<std::vector<double>> up, dn;
};

/// Fits the pulse offsets d_k from their brackets (ModelSlots::placement): the engine builds the
/// brackets from the path in each pass of its structure fit, asks for the offsets, and then moves
/// their common shift into the wheel's phase (the gauge).
class PulsePlacement {
 public:
  virtual ~PulsePlacement() = default;
  /// Writes offsets[k] (pulse spacings) and errors[k] (one standard error; < 0 when the brackets
  /// say nothing, offsets[k] then left as it was) for k = 0..P-1.
  virtual void fitOffsets(const OffsetBrackets& b, std::vector<double>& offsets, std::vector<double>& errors) const = 0;
};

/// Everything terms contribute to the prediction. Rebuilt by the engine before each evaluation.
struct ModelSlots {
  bool hasReference = false;  ///< input: the log has ref_rpm (set by the engine)
  int pulsesPerRev = 0;       ///< input: the log's P (set by the engine)
  std::vector<const TrajectoryBasis*> bases;
  std::vector<std::vector<double>*> coefficients;     ///< one vector per basis, owned by the term
  std::vector<char> basisFixed;                       ///< per basis: coefficients given by the user, not fitted
  bool basesSpanAffine = false;                       ///< the bases contain constant and linear functions of time
                                                      ///< (a spline): the engine then fits no separate phase/speed
  const PulsePlacement* placement = nullptr;          ///< fits the pulse offsets from their brackets, or
  const std::vector<double>* fixedOffsets = nullptr;  ///< the offsets are these (pulse spacings, P values)
  double coherentJitterSec = 0.0;                     ///< sampling-instant noise (moves the whole boundary)
  double edgeJitterSec = 0.0;                         ///< per-edge timing noise
  std::vector<const SlipChannel*> slips;
  const EdgeFilter* edgeFilter = nullptr;  ///< which edges the input accepts (none: every pulse)
  const CounterModel* counter = nullptr;   ///< the counter between the edges and the log (none: exact)
};

/// Registers a basis with its coefficient vector (helper for contribute()).
inline void addBasis(ModelSlots& s, const TrajectoryBasis* b, std::vector<double>* coef, bool fixed) {
  s.bases.push_back(b);
  s.coefficients.push_back(coef);
  s.basisFixed.push_back(fixed ? 1 : 0);
}

/// One fitted parameter as reported (terminal and JSON).
struct FittedParam {
  std::string key;
  double value = 0.0;
  double uncertainty = -1.0;  ///< one standard error; < 0 when not estimated
  std::string unit;
  bool perPulse = false;  ///< one of P values, one per pulse (the offsets d_k): the HTML report shows
                          ///< these in its per-pulse chart, not in its table of parameters
};

/// An engine's fitted structure, opaque to the terms (FitContext::saveStructure).
class StructureSnapshot {
 public:
  virtual ~StructureSnapshot() = default;
};

/// What a term may ask of the engine while it fits itself.
class FitContext {
 public:
  virtual ~FitContext() = default;
  virtual int pulsesPerRev() const = 0;
  virtual double tsSec() const = 0;
  virtual bool hasReference() const = 0;
  virtual std::size_t samples() const = 0;
  virtual const std::vector<std::int64_t>& counts() const = 0;
  virtual const std::vector<double>& referenceRpm() const = 0;
  /// Log-likelihood of the log under the current model (all terms, current parameters), nats.
  virtual double logLikelihood() = 0;
  /// Refits everything linear (phase, speed, trajectory bases, pulse offsets) for the current
  /// noise parameters, then returns the log-likelihood.
  virtual double refitStructure() = 0;
  /// The same with at most `iterations` path/fit alternations: a cheap trial for screening.
  virtual double refitStructureQuick(int iterations) = 0;
  /// Forgets the fitted trajectory and path: the next refit starts cold (from the reference or
  /// from the counts' spectrum), for a term whose value changes what the counts mean.
  virtual void restartStructure() = 0;
  /// The fitted structure (trajectory, path, offsets, the terms' linear coefficients) as an
  /// opaque copy, and back: a term that tries a cold start keeps the warm fit when it was better
  /// (e.g. a jitter can make a phase far from the current one the most likely).
  virtual std::unique_ptr<StructureSnapshot> saveStructure() const = 0;
  virtual void restoreStructure(const StructureSnapshot& s) = 0;
  /// Current trajectory: u_n (pulse spacings) and its speed (spacings/s) at boundaries 0..N.
  virtual const std::vector<double>& trajectory() const = 0;
  virtual const std::vector<double>& speed() const = 0;
  /// The engine's current offsets (pulse spacings) and their standard errors.
  virtual const std::vector<double>& offsets() const = 0;
  virtual const std::vector<double>& offsetErrors() const = 0;
  /// Residual of the bracket fit at each boundary: u_n minus the middle of its bracket.
  virtual const std::vector<double>& bracketResiduals() const = 0;
  /// Number of slips (unexplained count jumps) on the most likely path, negative and positive.
  virtual void slipCounts(std::int64_t& lost, std::int64_t& extra) const = 0;
  /// Sum of the true counts on the most likely path (pulses that passed).
  virtual double truePulses() const = 0;
  /// For a term whose fit tries a second start from a restarted structure (restartStructure())
  /// beside the fit from the current one: an independent copy of this context (the same log and
  /// structure, a copy of every term; `selfCopy` is set to the copy of `self`), on which that
  /// start may run on another thread (runBeside()) with the same result as after the first start.
  /// nullptr (run the starts one after the other) when no other thread is free to run it, or when
  /// a restarted fit reads what the first start leaves (a trajectory basis: its coefficients).
  virtual std::unique_ptr<FitContext> forkForRestart(const ModelTerm& self, ModelTerm*& selfCopy) {
    (void)self;
    selfCopy = nullptr;
    return nullptr;
  }
  /// For a term that evaluates the log-likelihood at several values of its own parameters on a
  /// structure that none of them changes (logLikelihood() refits nothing once it is fitted): the
  /// copy forkForRestart() makes, on which those evaluations may run beside (runBeside()) with the
  /// same values; with a trajectory basis too, since no restart reads its coefficients. nullptr
  /// when no other thread is free to run them. The default: forkForRestart().
  virtual std::unique_ptr<FitContext> forkForEvaluation(const ModelTerm& self, ModelTerm*& selfCopy) {
    return forkForRestart(self, selfCopy);
  }
  /// Runs `here` (on this context) and `beside` (on a fork of it), possibly at the same time on two
  /// threads; returns when both have ended.
  virtual void runBeside(const std::function<void()>& here, const std::function<void()>& beside) {
    here();
    beside();
  }
  /// Takes over the fitted structure of a fork from forkForRestart() (its start won), as
  /// restoreStructure() takes a snapshot.
  virtual void adoptStructure(FitContext& fork) { (void)fork; }
  /// The most edges a model's edge filter accepts in one sample from t0Sec to t1Sec (the sample's
  /// nominal boundary times), along any trajectory (e.g. a dead time tau: floor((t1 - t0) / tau) + 1).
  using MostAcceptedEdges = std::function<std::int64_t(double t0Sec, double t1Sec)>;
  /// An upper bound on the log-likelihood (logLikelihood(), and what refitStructure() and
  /// refitStructureQuick() return) of the current terms over EVERY trajectory the model's edge filter
  /// walks, given that the filter accepts at most mostAccepted(t0, t1) edges in each sample: a term
  /// may compare it with a likelihood it has and skip a cold start that cannot beat it. Exact (the
  /// engine's forward pass with the filter's sharp emission; docs/analysis.md, "Fourteenth round"):
  /// with A_b the edges accepted by boundary b, a path on its prediction at both ends of a sample
  /// pays at most the sample's largest transition probability over the slips delta = n - c with
  /// 0 <= n <= mostAccepted (c the logged count), a path that enters the prediction from off it at
  /// most the row's largest probability, and a path off it at most the emission floor times the
  /// row's sum. Not a bound for a trajectory the filter cannot walk (EdgeFilter::accept() false, a
  /// failed fit the engine then models without the filter). +infinity when there is no such bound
  /// (the default; the engine: no edge filter, a counter model, slip channels by pulse or history).
  /// The engine rebuilds its slots and slip tables for it, as a refit does.
  virtual double logLikelihoodBoundForAccepted(const MostAcceptedEdges& mostAccepted) {
    (void)mostAccepted;
    return std::numeric_limits<double>::infinity();
  }
};

class ModelTerm {
 public:
  virtual ~ModelTerm() = default;
  virtual const Effect& effect() const = 0;
  virtual std::unique_ptr<ModelTerm> clone() const = 0;
  /// User-given values (analyze --effect NAME:key=value). A term whose every parameter is given
  /// is fixed and not fitted. Returns "" or an error.
  virtual std::string setFixed(const Params& p) = 0;
  virtual bool fixed() const { return fixed_; }
  /// False when this log cannot show the effect at all (e.g. a clock error without a reference
  /// speed): the diagnosis then reports it as not identifiable instead of fitting it.
  virtual bool identifiable(const FitContext& /*ctx*/) const { return true; }
  /// Registers the term's pieces for the next evaluation.
  virtual void contribute(ModelSlots& slots) = 0;
  /// Fits the term's own parameters (the engine refits the linear structure as asked).
  virtual void fit(FitContext& ctx) = 0;
  /// True when everything the term has is fitted by the engine's structure fit (fit() does
  /// nothing), so no extra refit is needed for it.
  virtual bool fittedByStructure() const { return false; }
  /// True when fit() starts every trial from a cold structure (FitContext::restartStructure) and
  /// keeps the best trial, so the fitted state it is given does not matter: the diagnosis then
  /// fits the candidate once, not also from scratch, when it is the model's only free term.
  virtual bool fitStartsCold() const { return false; }
  /// Free parameters, for the BIC penalty (P: pulses per revolution of the log).
  virtual int degreesOfFreedom(int pulsesPerRev) const = 0;
  virtual std::vector<FittedParam> fitted(const FitContext& ctx) const = 0;
  /// Evidence in words a wheel engineer understands, from the fitted values.
  virtual std::string evidence(const FitContext& ctx) const = 0;
  /// The largest pulse misplacement (the paper's theta_e, deg) the fitted term implies, for the
  /// report's speed check (eq 30); 0 for a term that does not move the pulses.
  virtual double misplacementDeg(const FitContext& /*ctx*/) const { return 0.0; }
  /// Warm: the term's values are already fitted to this log (an effect the diagnosis accepted
  /// earlier; `samples` is the log's length, so a copy fitted on the whole log is not warm on a
  /// block of it): fit() may then refine them about their current values instead of searching its
  /// whole range from cold starts. A refine that ends at the edge of its range falls back to the
  /// full search. A term without a cheaper refinement ignores it. Copied by clone().
  void setWarm(std::size_t samples) { warmSamples_ = samples; }
  bool warm(const FitContext& ctx) const { return warmSamples_ != 0 && warmSamples_ == ctx.samples(); }

 protected:
  bool fixed_ = false;
  std::size_t warmSamples_ = 0;
};

}  // namespace rwtacho::effects
