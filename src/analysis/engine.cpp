// The analysis engine (include/rwtacho/analysis/engine.hpp).
#include "rwtacho/analysis/engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include "pulse_slips.hpp"
#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/numeric/fft.hpp"
#include "rwtacho/numeric/linalg.hpp"

namespace rwtacho::analysis {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr int kBaseHalfWidth = 3;  // states either side of the predicted pulse index
// The hinge targets a point this far inside each bracket (pulse spacings): the squared hinge then
// weighs a bracket violated by a hair as much as a real one, so many boundaries just outside their
// bracket (a categorical error: a wrong count) outweigh a few gross outliers (path errors).
constexpr double kInsideMargin = 0.02;
constexpr double kFineMargin = 1e-5;      // the fine phase: just inside the half-open bracket
constexpr double kMidWeightFine = 1e-12;  // ... with a centre pull too weak to bias an active row
constexpr double kFineProximal = 1e-2;    // ... and a pull to the coarse solution (scaled parameters)
constexpr double kGrossViolation = 0.25;  // the fine phase ignores rows this far outside
constexpr std::array<double, 5> kAnneal{0.2, 0.1, 0.05, 0.02, 0.01};  // pulse spacings
constexpr double kAnnealSlipFraction = 0.005;                         // anneal when more samples than this slipped
constexpr double kPathChangeFraction = 1e-5;                          // structure fit converged: path this stable
constexpr double kMidWeight = 1e-6;  // weight of "stay near the bracket centre" in the hinge fit (tiny: it only picks a
                                     // point inside the feasible set)
constexpr double kGapFactor = 1.5;   // a time step above 1.5 Ts is a gap (lost samples)
constexpr double kStructureEmissionFloor = 1e-3;  // see refitStructure()
constexpr double kHuber = 0.05;                   // pulse spacings: the hinge fit's robust threshold
constexpr std::size_t kProgressiveBlock = 256;    // samples of the first block of progressiveStart()
// referenceStart()'s phase scan runs on at most this many boundaries: the reference and the terms fix
// the rest of the trajectory, and a longer scan costs 64 forward passes per cold start (issue 13)
constexpr std::size_t kReferenceScanBoundaries = 8192;
// States below this (relative to the window's total or maximum) carry no weight worth the work:
// below the floors' products (1e-6 squared), far below any reported digit.
constexpr double kPrune = 1e-13;                 // forward pass (probabilities, normalised to sum 1)
constexpr double kPruneViterbi = 1e-24;          // Viterbi (relative to the best state): paths this far
                                                 // behind do not come back within a window of states
constexpr double kMaxPulsesPerSampleWalk = 1e6;  // a trajectory this fast is broken: do not walk it
constexpr double kDebounceFastMargin = 1e-9;     // computeDebounce()'s exact fast path: relative margin
constexpr double kDebounceFastMarginSec = 1e-9;  // ... and absolute (rounding of times up to 1e6 s)
constexpr double kMaxTrajectoryError = 1e4;      // pulses between u and the path: a diverged fit
// The slip tables cover delta = -H..H, H = kBaseHalfWidth + kSlipWindowSpread * (the channels'
// deltaSpread: mean plus spread); the window of states only kBaseHalfWidth + 1 + kSlipStateSd
// standard deviations of the slip either side of its mean (prepareSlips()).
constexpr double kSlipWindowSpread = 5.0;
constexpr double kSlipStateSd = 5.0;
constexpr std::int64_t kTransitionCacheCounts = 1 << 16;  // logged counts with a cached transition row
constexpr double kNominalSlipFloor = 1e-6;                // prepareSlips(): the floor of the row that sizes the window
constexpr double kSharpBoundary = 1e-9;                   // pulse spacings: a boundary spread below this is sharp
constexpr double kEntropyPrune = 1e-12;                   // the noise floor's predictive sum skips states below this
constexpr double kMinSum = 1e-300;                        // a sample nothing explains: its probability, not zero
// runForward()'s early stop of a pass that cannot win: a margin (relative to the target) far above
// the rounding of the sums, so the bound never stops a pass that would have won
constexpr double kAbandonMargin = 1e-9;
// fitAll() and structureLoop(): a refit that gains less than this (nats per sample) has converged
constexpr double kGainPerSample = 1e-6;
constexpr int kFitAllRefits = 4;       // fitAll(): structure refits while they still gain ...
constexpr int kFitAllRoundRefits = 3;  // ... and after each round of the terms' own fits

double normalCdf(double z) { return 0.5 * std::erfc(-z * 0.70710678118654752); }
}  // namespace

Observations Observations::slice(std::size_t first, std::size_t n) const {
  Observations o;
  o.pulsesPerRev = pulsesPerRev;
  o.tsSec = tsSec;
  const std::size_t end = std::min(size(), first + n);
  o.t.assign(t.begin() + static_cast<std::ptrdiff_t>(first), t.begin() + static_cast<std::ptrdiff_t>(end));
  o.counts.assign(counts.begin() + static_cast<std::ptrdiff_t>(first),
                  counts.begin() + static_cast<std::ptrdiff_t>(end));
  if (hasRef()) {
    o.refRpm.assign(refRpm.begin() + static_cast<std::ptrdiff_t>(first),
                    refRpm.begin() + static_cast<std::ptrdiff_t>(end));
  }
  return o;
}

std::unique_ptr<effects::ModelTerm> makeTerm(const std::string& effectName) {
  const effects::Effect* e = effects::findEffect(effectName);
  return e == nullptr ? nullptr : e->makeTerm();
}

// ------------------------------------------------------------------------------------------------
// Impl: boundaries, the design of the linear trajectory, the HMM
// ------------------------------------------------------------------------------------------------

struct Engine::Impl {
  // ---- data layout ----
  std::size_t nSamples = 0;
  std::size_t nBoundaries = 0;
  std::vector<std::size_t> sampleEnd;   // boundary index at the end of sample n
  std::vector<char> isReset;            // boundary starts a segment (no count leads into it)
  std::vector<double> tB;               // nominal time of each boundary
  std::vector<double> refBase;          // integrated |ref_rpm| in pulse spacings (0 without ref)
  std::vector<double> nominalSpeed;     // |ref_rpm| in spacings/s, or the mean count rate
  std::vector<std::int64_t> countsEff;  // counts after the counter model (unwrapped)
  int P = 0;
  double ts = 0.0;
  bool hasRef = false;

  // ---- model ----
  effects::ModelSlots slots;
  std::vector<double> theta;  // linear trajectory parameters
  int nAffine = 0;            // 0, 1 (phase) or 2 (phase, speed)
  double tCentre = 0.0;
  double tScale = 1.0;
  double uShift = 0.0;             // fixes the gauge between pulse offsets and phase
  std::vector<std::int64_t> path;  // most likely A_b
  bool havePath = false;
  bool haveTheta = false;
  bool startEvaluable = false;  // referenceStart() left theta describing its trajectory

  // ---- debounce (accepted pulses) ----
  std::vector<std::int64_t> accepted;        // pulse indices j of accepted edges, increasing
  std::vector<std::int64_t> acceptedBefore;  // per boundary: number of accepted edges <= u_b, minus 1
  std::int64_t acceptedBase = 0;             // j index of the first candidate pulse

  // ---- slip pmf cache: one row of 2H+1 values per true count (a single row without channels) ----
  int deltaHalf = kBaseHalfWidth;  // H: the slip tables cover delta = -H..H
  int stateHalf = kBaseHalfWidth;  // W <= H: the forward/Viterbi window holds 2W+1 states
  std::vector<double> transFlat;   // per logged count c: the 2H+1 transition probabilities
  std::vector<char> transFilled;
  bool fullSlipWindow = false;  // EngineOptions::fullSlipWindow
  std::vector<double> pmfFlat;
  std::vector<char> pmfFilled;
  std::vector<double> pmfMean;
  PulseSlips pulseSlips;  // the tables of channels that depend on which pulses pass (pulse_slips.hpp)

  // Viterbi storage
  std::vector<std::int64_t> winLo;
  std::vector<std::uint16_t> back;  // per boundary * maxWin
  int maxWin = 0;
};

Engine::Engine(const Observations& obs, EngineOptions opt) : obs_(obs), opt_(opt), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.fullSlipWindow = opt_.fullSlipWindow;
  m.P = obs_.pulsesPerRev;
  m.ts = obs_.tsSec;
  m.hasRef = obs_.hasRef();
  m.nSamples = obs_.size();
  m.sampleEnd.resize(m.nSamples);
  // boundaries: a reset boundary at the start of each segment, then one per sample
  std::size_t b = 0;
  for (std::size_t n = 0; n < m.nSamples; ++n) {
    const bool gap = n == 0 || (obs_.t[n] - obs_.t[n - 1]) > kGapFactor * m.ts;
    if (gap) {
      m.tB.push_back(obs_.t[n] - m.ts);
      m.isReset.push_back(1);
      ++b;
    }
    m.tB.push_back(obs_.t[n]);
    m.isReset.push_back(0);
    m.sampleEnd[n] = b;
    ++b;
  }
  m.nBoundaries = b;
  m.refBase.assign(m.nBoundaries, 0.0);
  if (m.hasRef) {
    // trapezoid integral of |ref| through every boundary (across gaps too), pulse spacings
    const double k = m.P / 60.0;
    std::vector<double> w(m.nBoundaries);
    for (std::size_t n = 0; n < m.nSamples; ++n) {
      w[m.sampleEnd[n]] = std::fabs(obs_.refRpm[n]);
    }
    for (std::size_t i = 0; i < m.nBoundaries; ++i) {
      if (m.isReset[i] != 0) {
        w[i] = w[i + 1];  // the speed at the segment start: the first sample's reference
      }
    }
    for (std::size_t i = 1; i < m.nBoundaries; ++i) {
      m.refBase[i] = m.refBase[i - 1] + 0.5 * (w[i - 1] + w[i]) * k * (m.tB[i] - m.tB[i - 1]);
    }
    m.nominalSpeed.resize(m.nBoundaries);
    for (std::size_t i = 0; i < m.nBoundaries; ++i) {
      m.nominalSpeed[i] = w[i] * k;
    }
  } else {
    double sum = 0.0;
    for (auto c : obs_.counts) {
      sum += static_cast<double>(c);
    }
    m.nominalSpeed.assign(m.nBoundaries, sum / (static_cast<double>(std::max<std::size_t>(m.nSamples, 1)) * m.ts));
  }
  m.tCentre = 0.5 * (m.tB.front() + m.tB.back());
  m.tScale = std::max(0.5 * (m.tB.back() - m.tB.front()), m.ts);
  m.countsEff = obs_.counts;
  u_.assign(m.nBoundaries, 0.0);
  speed_.assign(m.nBoundaries, 0.0);
  offsets_.assign(static_cast<std::size_t>(m.P), 0.0);
  offsetErr_.assign(static_cast<std::size_t>(m.P), -1.0);
  bracketResid_.assign(m.nBoundaries, 0.0);
}

Engine::~Engine() = default;

std::unique_ptr<Engine> Engine::fork(std::vector<std::unique_ptr<effects::ModelTerm>> terms) const {
  auto e = std::make_unique<Engine>(obs_, opt_);
  e->terms_ = std::move(terms);
  Impl& d = *e->impl_;
  const Impl& s = *impl_;
  d.path = s.path;
  d.havePath = s.havePath;
  d.uShift = s.uShift;
  d.theta = s.theta;  // kept only if the new layout matches (refitStructure checks)
  d.nAffine = s.nAffine;
  d.haveTheta = s.haveTheta;
  e->u_ = u_;
  e->speed_ = speed_;
  e->offsets_ = offsets_;
  e->offsetErr_ = offsetErr_;
  e->bracketResid_ = bracketResid_;
  return e;
}

void Engine::setTerms(std::vector<std::unique_ptr<effects::ModelTerm>> terms) {
  terms_ = std::move(terms);
  impl_->haveTheta = false;
}

std::vector<std::unique_ptr<effects::ModelTerm>> Engine::cloneTerms() const {
  std::vector<std::unique_ptr<effects::ModelTerm>> out;
  for (const auto& t : terms_) {
    out.push_back(t->clone());
  }
  return out;
}

namespace {

void rebuildSlots(const std::vector<std::unique_ptr<effects::ModelTerm>>& terms, effects::ModelSlots& slots,
                  bool hasRef, int pulsesPerRev) {
  slots = effects::ModelSlots{};
  slots.hasReference = hasRef;
  slots.pulsesPerRev = pulsesPerRev;
  for (const auto& t : terms) {
    t->contribute(slots);
  }
}

}  // namespace

int Engine::degreesOfFreedom() const {
  // into a local: the diagnosis asks one shared engine for its degrees of freedom from every
  // candidate thread at once, so a const method must not write the engine's own slots (the
  // ThreadSanitizer run of Analyze.ResultDoesNotDependOnTheNumberOfThreads found that race);
  // fit and evaluate rebuild impl_->slots themselves
  effects::ModelSlots s;
  rebuildSlots(terms_, s, obs_.hasRef(), obs_.pulsesPerRev);
  int dof = s.basesSpanAffine ? 0 : (obs_.hasRef() ? 1 : 2);
  for (const auto& t : terms_) {
    dof += t->degreesOfFreedom(obs_.pulsesPerRev);
  }
  return dof;
}

// ------------------------------------------------------------------------------------------------
// helpers on the geometry
// ------------------------------------------------------------------------------------------------

namespace {

struct Geometry {
  const std::vector<double>* d;
  int P;
  double pos(std::int64_t j) const {
    std::int64_t k = j % P;
    k += k < 0 ? P : 0;
    return static_cast<double>(j) + (*d)[static_cast<std::size_t>(k)];
  }
  /// A(u): the last pulse index with pos(j) <= u.
  std::int64_t index(double u) const {
    auto j = static_cast<std::int64_t>(std::floor(u)) + 2;
    for (int i = 0; i < 6 && pos(j) > u; ++i) {
      --j;
    }
    return j;
  }
};

}  // namespace

// ------------------------------------------------------------------------------------------------
// model assembly
// ------------------------------------------------------------------------------------------------

// Column layout of the linear trajectory: [phase][speed] then every basis.
struct Design {
  int nAffine = 0;
  std::vector<int> basisOffset;
  int nCols = 0;
  int maxNnz = 0;
};

static Design layout(const Engine::Impl& m) {
  Design d;
  d.nAffine = m.slots.basesSpanAffine ? 0 : (m.hasRef ? 1 : 2);
  d.nCols = d.nAffine;
  d.maxNnz = d.nAffine;
  for (std::size_t i = 0; i < m.slots.bases.size(); ++i) {
    const auto* b = m.slots.bases[i];
    d.maxNnz += b->maxNonZero();
    if (m.slots.basisFixed[i] != 0) {
      d.basisOffset.push_back(-1);  // known coefficients: part of the constant term
      continue;
    }
    d.basisOffset.push_back(d.nCols);
    d.nCols += b->size();
  }
  return d;
}

// ------------------------------------------------------------------------------------------------
// trajectory
// ------------------------------------------------------------------------------------------------

namespace {

/// Evaluates the sparse design row of boundary b.
int designRow(const Engine::Impl& m, const Design& d, const effects::BasisContext& ctx, std::size_t b, int* idx,
              double* val, double* fixedPart = nullptr) {
  int k = 0;
  double fixedSum = 0.0;
  if (d.nAffine >= 1) {
    idx[k] = 0;
    val[k++] = 1.0;
  }
  if (d.nAffine >= 2) {
    idx[k] = 1;
    val[k++] = (m.tB[b] - m.tCentre) / m.tScale;
  }
  for (std::size_t i = 0; i < m.slots.bases.size(); ++i) {
    const int n = m.slots.bases[i]->eval(ctx, b, idx + k, val + k);
    if (d.basisOffset[i] < 0) {
      const std::vector<double>* c = m.slots.coefficients[i];
      for (int j = 0; j < n; ++j) {
        const auto ci = static_cast<std::size_t>(idx[k + j]);
        fixedSum += (c != nullptr && ci < c->size()) ? val[k + j] * (*c)[ci] : 0.0;
      }
      continue;  // not a column
    }
    for (int j = 0; j < n; ++j) {
      idx[k + j] += d.basisOffset[i];
    }
    k += n;
  }
  if (fixedPart != nullptr) {
    *fixedPart = fixedSum;
  }
  return k;
}

}  // namespace

static void computeSpeed(const Engine::Impl& m, const std::vector<double>& u, std::vector<double>& speed) {
  const std::size_t B = m.nBoundaries;
  for (std::size_t b = 0; b < B; ++b) {
    std::size_t lo = b;
    std::size_t hi = b;
    if (b > 0 && m.isReset[b] == 0) {
      lo = b - 1;
    }
    if (b + 1 < B && m.isReset[b + 1] == 0) {
      hi = b + 1;
    }
    speed[b] = (hi > lo) ? (u[hi] - u[lo]) / (m.tB[hi] - m.tB[lo]) : (m.hasRef ? 0.0 : 0.0);
  }
}

// Builds u from theta (and the reference). The basis context sees the previous u as its base.
/// The terms hold their own trajectory coefficients; theta holds the free ones side by side.
/// Pull: the terms' current values into theta (missing ones 0).
static void pullCoefficients(Engine::Impl& m, const Design& d) {
  for (std::size_t i = 0; i < m.slots.bases.size(); ++i) {
    if (d.basisOffset[i] < 0) {
      continue;
    }
    const std::vector<double>* c = m.slots.coefficients[i];
    for (int k = 0; k < m.slots.bases[i]->size(); ++k) {
      m.theta[static_cast<std::size_t>(d.basisOffset[i] + k)] =
          (c != nullptr && static_cast<std::size_t>(k) < c->size()) ? (*c)[static_cast<std::size_t>(k)] : 0.0;
    }
  }
}

/// Push: theta's values back to their terms.
static void pushCoefficients(Engine::Impl& m, const Design& d) {
  for (std::size_t i = 0; i < m.slots.bases.size() && i < d.basisOffset.size(); ++i) {
    std::vector<double>* c = m.slots.coefficients[i];
    if (c != nullptr && d.basisOffset[i] >= 0) {
      c->assign(m.theta.begin() + d.basisOffset[i], m.theta.begin() + d.basisOffset[i] + m.slots.bases[i]->size());
    }
  }
}

static void computeTrajectory(Engine::Impl& m, const Design& d, std::vector<double>& u, std::vector<double>& speed) {
  std::vector<double> prev = u;
  effects::BasisContext ctx{m.nBoundaries, m.tB.data(), prev.data(), speed.data(), m.nominalSpeed.data(), m.P, m.ts};
  for (const auto* basis : m.slots.bases) {
    basis->prepare(ctx);
  }
  std::vector<int> idx(static_cast<std::size_t>(std::max(d.maxNnz, 1)));
  std::vector<double> val(idx.size());
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    double fixedPart = 0.0;
    const int n = designRow(m, d, ctx, b, idx.data(), val.data(), &fixedPart);
    double x = m.refBase[b] + fixedPart + m.uShift;
    for (int k = 0; k < n; ++k) {
      x += val[static_cast<std::size_t>(k)] * m.theta[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
    }
    u[b] = x;
  }
  computeSpeed(m, u, speed);
}

// ------------------------------------------------------------------------------------------------
// the likelihood: forward algorithm (and Viterbi) over the true pulse index A_b
// ------------------------------------------------------------------------------------------------

namespace {

struct Emission {
  const Engine::Impl* m;
  Geometry g;
  const std::vector<double>* u;
  const std::vector<double>* speed;
  double floor;
  double annealSigma = 0.0;  // extra boundary spread (pulse spacings) used only while fitting

  bool debounced() const { return m->slots.debounceSec > 0.0 && !m->acceptedBefore.empty(); }

  std::int64_t predicted(std::size_t b) const {
    if (debounced()) {
      return m->acceptedBefore[b];
    }
    return g.index((*u)[b]);
  }

  /// An upper bound on every e[i] of row(b): the floor, or the most a single bin between two
  /// neighbouring pulses can hold when the whole boundary is spread (a normal of sigma sig puts at
  /// most erf(w / (2 sqrt 2 sig)) into an interval of width w: the widest bin, centred); 1
  /// otherwise.
  double maxProbability(std::size_t b, double widestBin) const {
    const double sigT2 =
        m->slots.coherentJitterSec * m->slots.coherentJitterSec + m->slots.edgeJitterSec * m->slots.edgeJitterSec;
    if (debounced() || !(sigT2 > 0.0 || annealSigma > 0.0)) {
      return 1.0;
    }
    if (m->slots.edgeJitterSec > 0.0 && m->slots.coherentJitterSec <= 0.0 && annealSigma <= 0.0) {
      return 1.0;  // each pulse independently: no bound used
    }
    const double sigModel = std::sqrt(sigT2) * std::fabs((*speed)[b]);
    const double sig = std::sqrt(sigModel * sigModel + annealSigma * annealSigma);
    if (sig < kSharpBoundary) {
      return 1.0;
    }
    return std::max(std::min(1.0, std::erf(widestBin / (2.0 * 1.4142135623730951 * sig))), floor);
  }

  /// e[i] = P(A_b = lo + i), floored, for i = 0..win-1: one pass per boundary.
  void row(std::size_t b, std::int64_t lo, int win, double* e) const {
    const double sigT2 =
        m->slots.coherentJitterSec * m->slots.coherentJitterSec + m->slots.edgeJitterSec * m->slots.edgeJitterSec;
    const double ub = (*u)[b];
    double sig = 0.0;
    if (!debounced() && (sigT2 > 0.0 || annealSigma > 0.0)) {
      const double sigModel = std::sqrt(sigT2) * std::fabs((*speed)[b]);
      sig = std::sqrt(sigModel * sigModel + annealSigma * annealSigma);
    }
    if (sig < kSharpBoundary) {
      const std::int64_t at = predicted(b);
      for (int i = 0; i < win; ++i) {
        e[i] = (lo + i == at) ? 1.0 : floor;
      }
      return;
    }
    if (m->slots.edgeJitterSec > 0.0 && m->slots.coherentJitterSec <= 0.0 && annealSigma <= 0.0) {
      // each pulse independently: A = (first - 1) + (#pulses among first..last whose jittered
      // position is <= u), a Poisson-binomial computed once for the boundary
      const auto span = static_cast<std::int64_t>(std::ceil(7.0 * sig)) + 2;
      const std::int64_t c = g.index(ub);
      const std::int64_t first = c - span;
      const auto n = static_cast<std::size_t>(2 * span + 1);
      thread_local std::vector<double> dp;
      dp.assign(n + 1, 0.0);
      dp[0] = 1.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double q = normalCdf((ub - g.pos(first + static_cast<std::int64_t>(i))) / sig);
        for (std::size_t k = i + 1; k-- > 0;) {
          dp[k + 1] += dp[k] * q;
          dp[k] *= (1.0 - q);
        }
      }
      for (int i = 0; i < win; ++i) {
        const std::int64_t k = lo + i - (first - 1);
        const double p = (k >= 0 && static_cast<std::size_t>(k) <= n) ? dp[static_cast<std::size_t>(k)] : 0.0;
        e[i] = std::max(p, floor);
      }
      return;
    }
    // the whole boundary moves: P(pos(a) <= u + noise < pos(a + 1))
    double prev = normalCdf((ub - g.pos(lo)) / sig);
    for (int i = 0; i < win; ++i) {
      const double next = normalCdf((ub - g.pos(lo + i + 1)) / sig);
      e[i] = std::max(prev - next, floor);
      prev = next;
    }
  }
};

}  // namespace

/// The slip pmf of `truePulses` pulses, pmf[delta + H] for delta = -H..H, cached by count.
static const double* slipPmf(Engine::Impl& m, std::int64_t truePulses, double slipFloor) {
  const int h = m.deltaHalf;
  const std::size_t width = static_cast<std::size_t>(2 * h + 1);
  const std::size_t row = m.slots.slips.empty() ? 0U : static_cast<std::size_t>(std::max<std::int64_t>(truePulses, 0));
  if (row >= m.pmfFilled.size()) {
    m.pmfFilled.resize(row + 1, 0);
    m.pmfFlat.resize((row + 1) * width, 0.0);
    m.pmfMean.resize(row + 1, 0.0);
  }
  double* pmf = m.pmfFlat.data() + row * width;
  if (m.pmfFilled[row] != 0) {
    return pmf;
  }
  std::fill(pmf, pmf + width, 0.0);
  pmf[h] = 1.0;
  std::vector<double> one(width);
  std::vector<double> conv(width);
  for (const auto* ch : m.slots.slips) {
    std::fill(one.begin(), one.end(), 0.0);
    ch->deltaPmf(static_cast<std::int64_t>(row), m.ts, h, one.data());
    std::fill(conv.begin(), conv.end(), 0.0);
    for (int i = -h; i <= h; ++i) {
      const double a = pmf[i + h];
      if (a == 0.0) {
        continue;
      }
      for (int j = -h; j <= h; ++j) {
        const int k = i + j;
        if (k >= -h && k <= h) {
          conv[static_cast<std::size_t>(k + h)] += a * one[static_cast<std::size_t>(j + h)];
        }
      }
    }
    std::copy(conv.begin(), conv.end(), pmf);
  }
  // floor: an unexplained slip of up to kBaseHalfWidth pulses either way
  const double keep = 1.0 - slipFloor * 2.0 * kBaseHalfWidth;
  double mean = 0.0;
  for (int i = -h; i <= h; ++i) {
    double& p = pmf[i + h];
    p = keep * p + ((i != 0 && std::abs(i) <= kBaseHalfWidth) ? slipFloor : 0.0);
    mean += i * p;
  }
  m.pmfMean[row] = mean;
  m.pmfFilled[row] = 1;
  return pmf;
}

static void prepareSlips(Engine::Impl& m) {
  double spread = 0.0;
  std::int64_t maxCount = 0;
  for (auto c : m.countsEff) {
    maxCount = std::max(maxCount, c);
  }
  for (const auto* ch : m.slots.slips) {
    spread += ch->deltaSpread(maxCount + 2, m.ts);
  }
  m.deltaHalf = kBaseHalfWidth + static_cast<int>(std::ceil(kSlipWindowSpread * spread));
  m.pulseSlips.prepare(m.slots.slips, m.deltaHalf, kBaseHalfWidth, m.P, m.ts);
  m.pmfFilled.clear();
  m.pmfFlat.clear();
  m.pmfMean.clear();
  m.transFilled.clear();
  m.transFlat.clear();
  m.stateHalf = m.deltaHalf;
  if (m.slots.slips.empty() || m.fullSlipWindow) {
    return;
  }
  // The window of states is centred on the expected slip (runForward), so it needs to span the
  // slip's spread about its mean, not the mean itself: at 150 pulses per sample a loss rate of a
  // few percent moves the mean by several pulses while the spread stays near its square root.
  // The standard deviation of the widest table (the largest count) sets the width; the states
  // left out carry the slip distribution's mass beyond kSlipStateSd standard deviations (the
  // bound in docs/analysis.md, checked against the full window in tests/analysis/test_engine.cpp).
  const double* pmf = slipPmf(m, maxCount + 2, kNominalSlipFloor);
  const std::size_t row = static_cast<std::size_t>(maxCount + 2);
  const double mean = m.pmfMean[row];
  double var = 0.0;
  for (int i = -m.deltaHalf; i <= m.deltaHalf; ++i) {
    var += (i - mean) * (i - mean) * pmf[i + m.deltaHalf];
  }
  const int w = kBaseHalfWidth + 1 + static_cast<int>(std::ceil(kSlipStateSd * std::sqrt(std::max(var, 0.0))));
  m.stateHalf = std::min(m.deltaHalf, w);
  m.pmfFilled.clear();  // the row above used a nominal floor: rebuild with the caller's
  m.pmfFlat.clear();
  m.pmfMean.clear();
}

static double expectedDelta(Engine::Impl& m, std::int64_t c, double slipFloor) {
  if (m.slots.slips.empty()) {
    return 0.0;
  }
  (void)slipPmf(m, c, slipFloor);
  return m.pmfMean[static_cast<std::size_t>(std::max<std::int64_t>(c, 0))];
}

/// The slip channels' own expected |delta| for a sample with c true pulses (no floor): the
/// exposure against which the report tests where the slips on the most likely path fall.
static double expectedAbsSlip(const Engine::Impl& m, std::int64_t c) {
  const int h = m.deltaHalf;
  std::vector<double> pmf(static_cast<std::size_t>(2 * h + 1));
  double mean = 0.0;
  for (const auto* ch : m.slots.slips) {
    std::fill(pmf.begin(), pmf.end(), 0.0);
    ch->deltaPmf(c, m.ts, h, pmf.data());
    for (int i = -h; i <= h; ++i) {
      mean += std::abs(i) * pmf[static_cast<std::size_t>(i + h)];
    }
  }
  return mean;
}

/// The transition probabilities of one sample with logged count c: trans[delta + H] =
/// P(delta | c + delta true pulses) for delta = -H..H (0 where c + delta < 0). Cached by count
/// (they depend on nothing else), so the forward and Viterbi inner loops read a table.
static const double* transitions(Engine::Impl& m, std::int64_t c, bool uniform, const double* t0, double slipFloor,
                                 std::vector<double>& scratch) {
  const int h = m.deltaHalf;
  const std::size_t width = static_cast<std::size_t>(2 * h + 1);
  const bool cached = c >= 0 && c < kTransitionCacheCounts;
  double* trans = scratch.data();
  if (cached) {
    const auto row = static_cast<std::size_t>(c);
    if (row >= m.transFilled.size()) {
      m.transFilled.resize(row + 1, 0);
      m.transFlat.resize((row + 1) * width, 0.0);
    }
    trans = m.transFlat.data() + row * width;
    if (m.transFilled[row] != 0) {
      return trans;
    }
    m.transFilled[row] = 1;
  }
  for (int d = -h; d <= h; ++d) {
    const std::int64_t mTrue = c + d;
    double v = 0.0;
    if (mTrue >= 0) {
      v = uniform ? t0[d + h] : slipPmf(m, mTrue, slipFloor)[d + h];
    }
    trans[static_cast<std::size_t>(d + h)] = v;
  }
  return trans;
}

namespace {

struct ForwardOut {
  double logLik = 0.0;
  std::vector<double>* nll = nullptr;      // per sample
  std::vector<double>* entropy = nullptr;  // per sample predictive entropy
  // A scan that keeps only the best of several passes (referenceStart()) stops a pass as soon as
  // it cannot end above this: logLik is then -inf. Exact: each sample adds at most the log of its
  // transition row's sum plus that of its largest emission (the previous states sum to 1).
  double abandonBelow = kNegInf;
};

int argmaxOf(const std::vector<double>& v) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(v.size()); ++i) {
    if (v[static_cast<std::size_t>(i)] > v[static_cast<std::size_t>(best)]) {
      best = i;
    }
  }
  return best;
}

}  // namespace

/// An upper bound on what one sample adds to the forward pass's log-likelihood over the first B
/// boundaries: the log of the largest transition row sum of the logged counts there (0 without
/// slip channels, whose row sums to 1; a loss channel's rows sum to about 1 / (1 - p)).
static double logTransitionBound(Engine::Impl& m, std::size_t B, bool uniform, const double* t0, double slipFloor,
                                 std::vector<double>& scratch) {
  const int tw = 2 * m.deltaHalf + 1;
  std::vector<char> seen;
  double maxSum = 1.0;
  std::size_t sample = 0;
  for (std::size_t b = 0; b < B; ++b) {
    if (m.isReset[b] != 0) {
      continue;
    }
    const std::int64_t c = m.countsEff[sample++];
    if (c >= 0 && c < kTransitionCacheCounts) {
      const auto k = static_cast<std::size_t>(c);
      if (k >= seen.size()) {
        seen.resize(k + 1, 0);
      }
      if (seen[k] != 0) {
        continue;
      }
      seen[k] = 1;
    }
    const double* trans = transitions(m, c, uniform, t0, slipFloor, scratch);
    double sum = 0.0;
    for (int d = 0; d < tw; ++d) {
      sum += trans[d];
    }
    maxSum = std::max(maxSum, sum);
  }
  return std::log(maxSum);
}

// The forward algorithm over A_b, windowed: the states lo..lo+2H around the most likely
// previous state advanced by the logged count (and the channels' expected slip).
static void runForward(Engine::Impl& m, const Emission& em, double slipFloor, ForwardOut& out) {
  const std::size_t B = m.nBoundaries;
  const int H = m.deltaHalf;  // slips -H..H
  const int W = m.stateHalf;  // states lo..lo+2W
  const int win = 2 * W + 1;
  const int tw = 2 * H + 1;
  std::vector<double> prev(static_cast<std::size_t>(win), 0.0);
  std::vector<double> cur(static_cast<std::size_t>(win), 0.0);
  std::vector<double> e(static_cast<std::size_t>(win), 0.0);
  std::vector<int> active(static_cast<std::size_t>(win), 0);
  std::vector<double> scratch(static_cast<std::size_t>(tw), 0.0);
  std::int64_t prevLo = 0;
  out.logLik = 0.0;
  std::size_t sample = 0;
  const bool uniform = m.slots.slips.empty();
  const double* t0 = uniform ? slipPmf(m, 0, slipFloor) : nullptr;
  // (not with channels that depend on which pulses pass: their rows are not the count's table)
  const bool mayAbandon =
      out.abandonBelow > kNegInf && out.nll == nullptr && out.entropy == nullptr && !m.pulseSlips.active();
  // what the samples after boundary b can add at most: per sample the log of the largest
  // transition row sum plus the log of the largest emission probability (a spread boundary cannot
  // put more than one bin's mass on one pulse index)
  std::vector<double> rest;
  if (mayAbandon) {
    const double gainBound = logTransitionBound(m, B, uniform, t0, slipFloor, scratch);
    double widest = 0.0;
    for (int k = 0; k < m.P; ++k) {
      widest = std::max(widest, em.g.pos(k + 1) - em.g.pos(k));
    }
    rest.assign(B + 1, 0.0);
    for (std::size_t b = B; b-- > 0;) {
      rest[b] = rest[b + 1];
      if (m.isReset[b] == 0) {
        rest[b] += gainBound + std::log(em.maxProbability(b, widest));
      }
    }
  }
  for (std::size_t b = 0; b < B; ++b) {
    if (m.isReset[b] != 0) {
      const std::int64_t lo = em.predicted(b) - W;
      em.row(b, lo, win, cur.data());
      double sum = 0.0;
      for (double x : cur) {
        sum += x;
      }
      for (double& x : cur) {
        x /= sum;
      }
      prevLo = lo;
      prev.swap(cur);
      continue;
    }
    const std::int64_t c = m.countsEff[sample];
    const double ed = expectedDelta(m, c, slipFloor);
    const std::int64_t lo = prevLo + argmaxOf(prev) + c + static_cast<std::int64_t>(std::llround(ed)) - W;
    em.row(b, lo, win, e.data());
    const std::int64_t shift = lo - prevLo - c;  // delta = shift + i - j
    // only the previous states that carry weight (the distribution is nearly one-hot)
    int nActive = 0;
    for (int j = 0; j < win; ++j) {
      if (prev[static_cast<std::size_t>(j)] > kPrune) {
        active[static_cast<std::size_t>(nActive++)] = j;
      }
    }
    const double* trans = transitions(m, c, uniform, t0, slipFloor, scratch);
    const bool byPulse = m.pulseSlips.active();
    const SlipStepSample here{sample, m.tB[b], m.countsEff.data()};
    double sum = 0.0;
    if (byPulse) {
      sum = m.pulseSlips.forwardStep(here, prev.data(), active.data(), nActive, prevLo, shift, c, win, e.data(),
                                     cur.data(), slipFloor);
    } else {
      // cur[i] = e[i] * sum_j prev[j] trans[shift + i - j]: the previous states in the outer loop,
      // each over the states its slips reach (the same sums in the same order as state by state)
      std::fill(cur.begin(), cur.end(), 0.0);
      for (int q = 0; q < nActive; ++q) {
        const int j = active[static_cast<std::size_t>(q)];
        const double pj = prev[static_cast<std::size_t>(j)];
        const auto iLo = static_cast<int>(std::max<std::int64_t>(0, j - shift - H));
        const auto iHi = static_cast<int>(std::min<std::int64_t>(win - 1, j - shift + H));
        const auto off = static_cast<std::ptrdiff_t>(shift - j + H);  // trans index of state 0
        for (int i = iLo; i <= iHi; ++i) {
          cur[static_cast<std::size_t>(i)] += pj * trans[off + i];
        }
      }
      for (int i = 0; i < win; ++i) {
        cur[static_cast<std::size_t>(i)] *= e[static_cast<std::size_t>(i)];
        sum += cur[static_cast<std::size_t>(i)];
      }
    }
    if (out.entropy != nullptr) {
      // the predictive distribution of the logged count, p(c') for c' near c, and its entropy
      double total = 0.0;
      std::vector<double> pc(static_cast<std::size_t>(tw), 0.0);
      std::vector<double> ec(static_cast<std::size_t>(3 * tw), 0.0);
      const std::int64_t eLo = prevLo + c - 2 * H;
      em.row(b, eLo, 3 * tw, ec.data());
      for (int dc = -H; dc <= H; ++dc) {
        const std::int64_t cc = c + dc;
        if (cc < 0) {
          continue;
        }
        double pcc = 0.0;
        for (int j = 0; j < win; ++j) {
          const double pj = prev[static_cast<std::size_t>(j)];
          if (pj <= kEntropyPrune) {
            continue;
          }
          for (int dd = -H; dd <= H; ++dd) {
            const std::int64_t mTrue = cc + dd;
            const std::int64_t a = prevLo + j + mTrue;
            const std::int64_t k = a - eLo;
            if (mTrue < 0 || k < 0 || k >= 3 * tw) {
              continue;
            }
            const double* t = byPulse   ? m.pulseSlips.pmf(here, prevLo + j + 1, mTrue, slipFloor)
                              : uniform ? t0
                                        : slipPmf(m, mTrue, slipFloor);
            pcc += pj * t[dd + H] * ec[static_cast<std::size_t>(k)];
          }
        }
        pc[static_cast<std::size_t>(dc + H)] = pcc;
        total += pcc;
      }
      double h = 0.0;
      for (double p : pc) {
        if (p > 0.0 && total > 0.0) {
          const double q = p / total;
          h -= q * std::log(q);
        }
      }
      (*out.entropy)[sample] = h;
    }
    if (!(sum > 0.0)) {
      sum = kMinSum;
    }
    const double lsum = std::log(sum);
    out.logLik += lsum;
    if (mayAbandon &&
        out.logLik + rest[b + 1] + kAbandonMargin * (1.0 + std::fabs(out.abandonBelow)) < out.abandonBelow) {
      out.logLik = kNegInf;
      return;
    }
    if (out.nll != nullptr) {
      (*out.nll)[sample] = -lsum;
    }
    const double inv = 1.0 / sum;
    for (double& x : cur) {
      x *= inv;
    }
    prevLo = lo;
    prev.swap(cur);
    ++sample;
  }
}

// Viterbi (max-product in the linear domain, renormalised by the maximum at each boundary),
// with the back pointers kept per boundary and a backtrack per segment.
static void runViterbi(Engine::Impl& m, const Emission& em, double slipFloor) {
  const std::size_t B = m.nBoundaries;
  const int H = m.deltaHalf;  // slips -H..H
  const int W = m.stateHalf;  // states lo..lo+2W
  const int win = 2 * W + 1;
  m.winLo.assign(B, 0);
  m.maxWin = win;
  m.back.assign(B * static_cast<std::size_t>(win), 0);
  m.path.assign(B, 0);
  std::vector<double> prev(static_cast<std::size_t>(win), 0.0);
  std::vector<double> cur(static_cast<std::size_t>(win), 0.0);
  std::vector<double> e(static_cast<std::size_t>(win), 0.0);
  std::vector<int> active(static_cast<std::size_t>(win), 0);
  std::vector<double> scratch(static_cast<std::size_t>(2 * H + 1), 0.0);
  std::vector<int> bestJ(static_cast<std::size_t>(win), 0);
  std::int64_t prevLo = 0;
  std::size_t sample = 0;
  std::size_t segStart = 0;
  const bool uniform = m.slots.slips.empty();
  const double* t0 = uniform ? slipPmf(m, 0, slipFloor) : nullptr;
  auto finishSegment = [&](std::size_t endB) {
    int s = argmaxOf(prev);
    for (std::size_t b = endB + 1; b-- > segStart;) {
      m.path[b] = m.winLo[b] + s;
      if (b > segStart) {
        s = m.back[b * static_cast<std::size_t>(win) + static_cast<std::size_t>(s)];
      }
    }
  };
  for (std::size_t b = 0; b < B; ++b) {
    if (m.isReset[b] != 0) {
      if (b > 0) {
        finishSegment(b - 1);
      }
      segStart = b;
      const std::int64_t lo = em.predicted(b) - W;
      em.row(b, lo, win, cur.data());
      m.winLo[b] = lo;
      prevLo = lo;
      prev.swap(cur);
      continue;
    }
    const std::int64_t c = m.countsEff[sample];
    const int best = argmaxOf(prev);
    const double ed = expectedDelta(m, c, slipFloor);
    const std::int64_t lo = prevLo + best + c + static_cast<std::int64_t>(std::llround(ed)) - W;
    em.row(b, lo, win, e.data());
    const std::int64_t shift = lo - prevLo - c;
    const double* trans = transitions(m, c, uniform, t0, slipFloor, scratch);
    int nActive = 0;
    for (int j = 0; j < win; ++j) {
      if (prev[static_cast<std::size_t>(j)] > kPruneViterbi) {
        active[static_cast<std::size_t>(nActive++)] = j;
      }
    }
    double mx = 0.0;
    const bool byPulse = m.pulseSlips.active();
    if (byPulse) {
      mx = m.pulseSlips.viterbiStep(SlipStepSample{sample, m.tB[b], m.countsEff.data()}, prev.data(), active.data(),
                                    nActive, prevLo, shift, c, win, e.data(), cur.data(),
                                    m.back.data() + b * static_cast<std::size_t>(win), best, slipFloor);
    } else {
      // the best predecessor of each state, the previous states in the outer loop (the first of
      // equal candidates wins, as state by state)
      std::fill(cur.begin(), cur.end(), 0.0);
      std::fill(bestJ.begin(), bestJ.end(), best);
      for (int q = 0; q < nActive; ++q) {
        const int j = active[static_cast<std::size_t>(q)];
        const double pj = prev[static_cast<std::size_t>(j)];
        const auto iLo = static_cast<int>(std::max<std::int64_t>(0, j - shift - H));
        const auto iHi = static_cast<int>(std::min<std::int64_t>(win - 1, j - shift + H));
        const auto off = static_cast<std::ptrdiff_t>(shift - j + H);  // trans index of state 0
        for (int i = iLo; i <= iHi; ++i) {
          const double v = pj * trans[off + i];
          if (v > cur[static_cast<std::size_t>(i)]) {
            cur[static_cast<std::size_t>(i)] = v;
            bestJ[static_cast<std::size_t>(i)] = j;
          }
        }
      }
      std::uint16_t* backRow = m.back.data() + b * static_cast<std::size_t>(win);
      for (int i = 0; i < win; ++i) {
        cur[static_cast<std::size_t>(i)] *= e[static_cast<std::size_t>(i)];
        mx = std::max(mx, cur[static_cast<std::size_t>(i)]);
        backRow[i] = static_cast<std::uint16_t>(bestJ[static_cast<std::size_t>(i)]);
      }
    }
    m.winLo[b] = lo;
    if (mx > 0.0) {
      const double inv = 1.0 / mx;
      for (double& v : cur) {
        v *= inv;
      }
    } else {
      std::fill(cur.begin(), cur.end(), 1.0);  // nothing reachable: restart uniformly
    }
    prevLo = lo;
    prev.swap(cur);
    ++sample;
  }
  if (B > 0) {
    finishSegment(B - 1);
  }
  m.havePath = true;
}

// ------------------------------------------------------------------------------------------------
// debounce: which pulses the input filter accepts along the current trajectory
// ------------------------------------------------------------------------------------------------

static void computeDebounce(Engine::Impl& m, const Geometry& g, const std::vector<double>& u) {
  m.acceptedBefore.clear();
  m.accepted.clear();
  if (m.slots.debounceSec <= 0.0) {
    return;
  }
  const double tau = m.slots.debounceSec;
  m.acceptedBefore.assign(m.nBoundaries, 0);
  // the shortest distance between neighbouring pulses, in spacings (for the fast path below)
  double minGap = std::numeric_limits<double>::infinity();
  for (int k = 0; k < m.P; ++k) {
    minGap = std::min(minGap, g.pos(k + 1) - g.pos(k));
  }
  std::int64_t acceptedCount = 0;  // accepted edges so far (index of the last one = count - 1)
  // Which pulses a dead time accepts depends on when the last one before the log was accepted
  // (at twice the pulse rate it keeps every other pulse: odd or even ones); the term fits it.
  double lastT = m.tB[0] - std::max(0.0, m.slots.debounceLeadSec);
  std::int64_t j = g.index(u[0]) + 1;  // next pulse to pass
  // the count before the first boundary: as if every earlier pulse had been accepted
  acceptedCount = g.index(u[0]) + 1;
  m.acceptedBase = acceptedCount;
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    if (b > 0) {
      const double u0 = u[b - 1];
      const double u1 = u[b];
      const double t0 = m.tB[b - 1];
      const double t1 = m.tB[b];
      if (!(std::fabs(u1 - u0) < kMaxPulsesPerSampleWalk)) {
        // a trajectory this far off is a failed fit: no debounce model on it
        m.acceptedBefore.clear();
        m.accepted.clear();
        return;
      }
      if (m.isReset[b] != 0) {
        // a gap: unobserved; resume from this boundary as if every pulse in the gap passed
        const std::int64_t jj = g.index(u1) + 1;
        for (; j < jj; ++j) {
          m.accepted.push_back(j);
          ++acceptedCount;
        }
      } else if (u1 > u0) {
        // Fast path, exact: when the first pulse of the sample comes at least the dead time after
        // the last accepted one and no two pulses in it are closer than the dead time (with a
        // relative margin far above rounding), the filter accepts every pulse of the sample.
        const double secPerSpacing = (t1 - t0) / (u1 - u0);
        const double clear = tau * (1.0 + kDebounceFastMargin) + kDebounceFastMarginSec;
        if (g.pos(j) <= u1 && minGap * secPerSpacing > clear && t0 + (g.pos(j) - u0) * secPerSpacing - lastT > clear) {
          const std::int64_t last = g.index(u1);
          for (; j <= last; ++j) {
            m.accepted.push_back(j);
            ++acceptedCount;
          }
          lastT = t0 + (g.pos(last) - u0) / (u1 - u0) * (t1 - t0);
        }
        // pulse by pulse: pos(j) with j mod P kept incrementally (no division per pulse)
        std::int64_t k = j % m.P;
        k += k < 0 ? m.P : 0;
        const double* offs = g.d->data();
        for (double pj = static_cast<double>(j) + offs[k]; pj <= u1;) {
          const double te = t0 + (pj - u0) / (u1 - u0) * (t1 - t0);
          if (te - lastT >= tau) {
            lastT = te;
            m.accepted.push_back(j);
            ++acceptedCount;
          }
          ++j;
          k = k + 1 == m.P ? 0 : k + 1;
          pj = static_cast<double>(j) + offs[k];
        }
      }
    }
    m.acceptedBefore[b] = acceptedCount - 1;
  }
}

// ------------------------------------------------------------------------------------------------
// structure fit
// ------------------------------------------------------------------------------------------------

static void unwrapCounts(Engine::Impl& m, const Observations& obs, const Geometry& g, const std::vector<double>& u,
                         bool haveTrajectory) {
  m.countsEff = obs.counts;
  if (m.slots.counterBits <= 0 || m.slots.counterBits >= 62) {
    return;
  }
  const auto mod = static_cast<double>(std::int64_t{1} << m.slots.counterBits);
  std::int64_t prev = -1;
  for (std::size_t n = 0; n < m.nSamples; ++n) {
    const std::size_t e = m.sampleEnd[n];
    double expect = 0.0;
    if (haveTrajectory) {
      expect = static_cast<double>(g.index(u[e]) - g.index(u[e - 1]));
    } else if (m.hasRef) {
      expect = std::fabs(obs.refRpm[n]) * m.P / 60.0 * m.ts;
    } else {
      expect = prev < 0 ? static_cast<double>(obs.counts[n]) : static_cast<double>(prev);
    }
    const auto c = static_cast<double>(obs.counts[n]);
    const double w = std::round((expect - c) / mod);
    m.countsEff[n] = static_cast<std::int64_t>(c + std::max(0.0, w) * mod);
    prev = m.countsEff[n];
  }
}

static void initialPath(Engine::Impl& m) {
  // cumulative observed counts, with each segment's start at its expected pulse index
  m.path.assign(m.nBoundaries, 0);
  std::int64_t a = 0;
  std::size_t sample = 0;
  double rate = 0.0;  // pulses per second, for gaps
  {
    std::int64_t sum = 0;
    for (auto c : m.countsEff) {
      sum += c;
    }
    rate = static_cast<double>(sum) / (static_cast<double>(std::max<std::size_t>(m.nSamples, 1)) * m.ts);
  }
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    if (m.isReset[b] != 0) {
      if (b > 0) {
        a += static_cast<std::int64_t>(std::llround(rate * (m.tB[b] - m.tB[b - 1])));
      }
    } else {
      a += m.countsEff[sample++];
    }
    m.path[b] = a;
  }
}

/// Everything that follows from a trajectory u: its speed, the pulses a debounce accepts, the
/// counts unwrapped against it.
static void deriveFromTrajectory(Engine::Impl& m, const Observations& obs, const Geometry& g,
                                 const std::vector<double>& u, std::vector<double>& speed) {
  computeSpeed(m, u, speed);
  computeDebounce(m, g, u);
  unwrapCounts(m, obs, g, u, true);
}

Engine::StructureState Engine::saveState() const {
  const Impl& m = *impl_;
  return StructureState{m.theta,  m.path,     m.haveTheta,   m.havePath,  m.uShift,         u_,         speed_,
                        offsets_, offsetErr_, bracketResid_, m.countsEff, m.acceptedBefore, m.accepted, m.acceptedBase};
}

void Engine::restoreState(const StructureState& st) {
  Impl& m = *impl_;
  m.theta = st.theta;
  m.path = st.path;
  m.haveTheta = st.haveTheta;
  m.havePath = st.havePath;
  m.uShift = st.uShift;
  u_ = st.u;
  speed_ = st.speed;
  offsets_ = st.offsets;
  offsetErr_ = st.offsetErr;
  bracketResid_ = st.resid;
  m.countsEff = st.countsEff;
  m.acceptedBefore = st.acceptedBefore;
  m.accepted = st.accepted;
  m.acceptedBase = st.acceptedBase;
  // the terms hold their own coefficients: hand them the restored ones
  const Design d = layout(m);
  if (static_cast<int>(m.theta.size()) == d.nCols) {
    pushCoefficients(m, d);
  }
}

void Engine::restartStructure() {
  Impl& m = *impl_;
  m.havePath = false;
  m.haveTheta = false;
  m.startEvaluable = false;
  m.uShift = 0.0;
  std::fill(offsets_.begin(), offsets_.end(), 0.0);
}

namespace {
struct EngineSnapshot final : effects::StructureSnapshot {
  EngineSnapshot(const void* o, std::function<void()> restore) : owner(o), restoreFn(std::move(restore)) {}
  const void* owner;
  std::function<void()> restoreFn;
};
}  // namespace

std::unique_ptr<effects::StructureSnapshot> Engine::saveStructure() const {
  // a snapshot restores only the engine that took it (it holds that engine's state)
  auto st = std::make_shared<StructureState>(saveState());
  auto* self = const_cast<Engine*>(this);
  return std::make_unique<EngineSnapshot>(this, [self, st]() { self->restoreState(*st); });
}

void Engine::restoreStructure(const effects::StructureSnapshot& s) {
  const auto* e = dynamic_cast<const EngineSnapshot*>(&s);
  if (e != nullptr && e->owner == this) {
    e->restoreFn();
  }
}

double Engine::refitStructureQuick(int iterations) {
  const int saved = opt_.maxStructureIterations;
  opt_.maxStructureIterations = std::max(1, iterations);
  const double ll = refitStructure();
  opt_.maxStructureIterations = saved;
  return ll;
}

double Engine::refitStructure() {
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef, m.P);
  const Design d = layout(m);
  if (!m.haveTheta || static_cast<int>(m.theta.size()) != d.nCols || m.nAffine != d.nAffine) {
    // A new layout (a term added or removed). If the phase/speed columns are the same, keep
    // them and start the new bases at zero (their terms' coefficients): the fit continues from
    // the previous model. Otherwise start from a centre fit to the current path (kept: it is
    // the previous model's most likely path, a far better start than the raw cumulative count).
    const std::vector<double> old = m.theta;
    const bool carry = m.haveTheta && m.nAffine == d.nAffine && old.size() >= static_cast<std::size_t>(d.nAffine);
    m.theta.assign(static_cast<std::size_t>(d.nCols), 0.0);
    if (carry) {
      std::copy(old.begin(), old.begin() + d.nAffine, m.theta.begin());
    }
    m.nAffine = d.nAffine;
    m.haveTheta = carry;
  }
  pullCoefficients(m, d);
  if (m.slots.fixedOffsets != nullptr && m.slots.fixedOffsets->size() == offsets_.size()) {
    offsets_ = *m.slots.fixedOffsets;
    std::fill(offsetErr_.begin(), offsetErr_.end(), 0.0);
  } else if (!m.slots.fitOffsets) {
    std::fill(offsets_.begin(), offsets_.end(), 0.0);
    std::fill(offsetErr_.begin(), offsetErr_.end(), -1.0);
  }
  Geometry g{&offsets_, m.P};
  unwrapCounts(m, obs_, g, u_, m.haveTheta);
  prepareSlips(m);
  if (!m.havePath) {
    if (!m.hasRef && d.nAffine == 2 && m.nSamples > 2 * kProgressiveBlock) {
      progressiveStart();
    } else if (m.hasRef) {
      referenceStart();
    } else {
      initialPath(m);
    }
  }

  const bool coldStart = !m.haveTheta;
  if (!coldStart) {
    return structureLoop(d, false);
  }
  if (m.startEvaluable) {
    // the reference start is a complete model (the reference, the terms, the best phase): it
    // is a candidate of the fit like any other state, so that a fit that locks onto a worse
    // fixed point (boundaries pulled onto pulses by a few jitter crossings when the count per
    // sample is a whole number) never ends worse than where it started
    m.startEvaluable = false;
    m.haveTheta = true;
  }
  // A cold start (a new layout or a new engine) is fitted twice: plainly, and with deterministic
  // annealing (the path found first with the boundaries blurred, then sharper), which escapes the
  // poor fixed points a hard 0/1 emission can lock onto; slips (missed pulses) favour the plain
  // fit, blurred-looking failures the annealed one. The better likelihood is kept.
  const StructureState start = saveState();
  const double plain = structureLoop(d, false);
  {
    // a fit whose path needed no more than a few unexplained slips is a genuine fixed point:
    // annealing is for broken paths (many compensating slips), not for missing effects
    std::int64_t lost = 0;
    std::int64_t extra = 0;
    slipCounts(lost, extra);
    if (static_cast<double>(lost + extra) <= kAnnealSlipFraction * static_cast<double>(m.nSamples)) {
      return plain;
    }
  }
  const StructureState plainState = saveState();
  restoreState(start);
  const double annealed = structureLoop(d, true);
  if (plain >= annealed) {
    restoreState(plainState);
    return plain;
  }
  return annealed;
}

double Engine::structureLoop(const Design& d, bool anneal) {
  Impl& m = *impl_;
  converged_ = false;
  Geometry g{&offsets_, m.P};
  std::vector<int> idx(static_cast<std::size_t>(std::max(d.maxNnz, 1)));
  std::vector<double> val(idx.size());
  std::vector<double> lo(m.nBoundaries), hi(m.nBoundaries);
  double lastLl = kNegInf;
  std::vector<std::int64_t> lastPath;
  // the best state seen: a fit that gets worse on the way (e.g. a path error) is undone
  struct Saved {
    double ll = kNegInf;
    std::vector<double> theta, offsets, offsetErr, u, speed, resid;
    std::vector<std::int64_t> path;
    double uShift = 0.0;
  } best;
  auto save = [&](double ll) {
    best.ll = ll;
    best.theta = m.theta;
    best.offsets = offsets_;
    best.offsetErr = offsetErr_;
    best.u = u_;
    best.speed = speed_;
    best.resid = bracketResid_;
    best.path = m.path;
    best.uShift = m.uShift;
  };
  if (m.haveTheta && m.havePath) {
    // the state we start from counts as a candidate too: a refit never ends worse than it began
    // (its trajectory from the current parameters and terms, not whatever u_ last held)
    computeTrajectory(m, d, u_, speed_);
    computeDebounce(m, g, u_);
    unwrapCounts(m, obs_, g, u_, true);
    Emission em0{&m, g, &u_, &speed_, opt_.emissionFloor};
    ForwardOut f0;
    runForward(m, em0, opt_.slipFloor, f0);
    save(f0.logLik);
    // and the path is that of the current parameters (a term may just have moved them, e.g. to
    // a starting value): brackets from an older path would pull the fit back where it was
    em0.floor = kStructureEmissionFloor;
    runViterbi(m, em0, opt_.slipFloor);
  }
  const bool coldStart = anneal;
  const int iterations = std::max(1, opt_.maxStructureIterations) + (coldStart ? static_cast<int>(kAnneal.size()) : 0);
  for (int it = 0; it < iterations; ++it) {
    // brackets of u_b from the path
    for (std::size_t b = 0; b < m.nBoundaries; ++b) {
      const std::int64_t a = m.path[b];
      if (m.slots.debounceSec > 0.0 && !m.acceptedBefore.empty()) {
        // the a-th accepted edge and the next accepted one
        auto acceptedPos = [&](std::int64_t which) {
          if (which < m.acceptedBase) {
            return g.pos(which);
          }
          const auto k = static_cast<std::size_t>(which - m.acceptedBase);
          if (k < m.accepted.size()) {
            return g.pos(m.accepted[k]);
          }
          const std::int64_t beyond = static_cast<std::int64_t>(k - m.accepted.size());
          return g.pos(m.accepted.empty() ? which : m.accepted.back() + 1 + beyond);
        };
        lo[b] = acceptedPos(a);
        hi[b] = acceptedPos(a + 1);
      } else {
        lo[b] = g.pos(a);
        hi[b] = g.pos(a + 1);
      }
    }
    // squared-hinge least squares on the linear parameters
    if (d.nCols > 0) {
      std::vector<double> prevU = u_;
      effects::BasisContext ctx{m.nBoundaries,         m.tB.data(), prevU.data(), speed_.data(),
                                m.nominalSpeed.data(), m.P,         m.ts};
      for (const auto* basis : m.slots.bases) {
        basis->prepare(ctx);
      }
      // the design, evaluated once for this iteration (CSR rows), and the column scales
      std::vector<std::size_t> rowStart(m.nBoundaries + 1, 0);
      std::vector<int> colIdx;
      std::vector<double> colVal;
      std::vector<double> rowFixed(m.nBoundaries, 0.0);
      colIdx.reserve(m.nBoundaries * static_cast<std::size_t>(std::max(d.maxNnz, 1)));
      colVal.reserve(colIdx.capacity());
      std::vector<double> scale(static_cast<std::size_t>(d.nCols), 0.0);
      for (std::size_t b = 0; b < m.nBoundaries; ++b) {
        const int n = designRow(m, d, ctx, b, idx.data(), val.data(), &rowFixed[b]);
        for (int k = 0; k < n; ++k) {
          double& sc = scale[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
          sc = std::max(sc, std::fabs(val[static_cast<std::size_t>(k)]));
          colIdx.push_back(idx[static_cast<std::size_t>(k)]);
          colVal.push_back(val[static_cast<std::size_t>(k)]);
        }
        rowStart[b + 1] = colIdx.size();
      }
      for (double& s : scale) {
        s = s > 0.0 ? s : 1.0;
      }
      std::vector<double> colScaled(colVal.size());  // the design in scaled parameters
      for (std::size_t at = 0; at < colVal.size(); ++at) {
        colScaled[at] = colVal[at] / scale[static_cast<std::size_t>(colIdx[at])];
      }
      std::vector<char> active(m.nBoundaries, 2);  // 2: unknown yet
      const bool first = !m.haveTheta;
      // Two phases. Coarse: a margin of kInsideMargin and Huber weights, robust to the path's
      // errors and decisive between many rows just outside and a few far outside. Fine: a hair's
      // margin with the gross rows (path errors, fixed by the next Viterbi pass) left out, so
      // every row that can be inside ends inside: a bracket is a yes/no constraint.
      bool finePhase = false;
      std::vector<double> coarseScaled;
      for (int inner = 0; inner < 60; ++inner) {
        numeric::NormalEquations ne(d.nCols);
        bool changed = false;
        for (std::size_t b = 0; b < m.nBoundaries; ++b) {
          const double fixedPart = rowFixed[b];
          const int n = static_cast<int>(rowStart[b + 1] - rowStart[b]);
          const int* rowIdx = colIdx.data() + rowStart[b];
          const double* rowVal = colScaled.data() + rowStart[b];
          const double mid = 0.5 * (lo[b] + hi[b]);
          const double y0 = m.refBase[b] + fixedPart + m.uShift;
          double target = mid;
          double w = 1.0;
          if (!(first && inner == 0)) {
            const double ub = u_[b];
            char a = 0;
            const double margin = std::min(finePhase ? kFineMargin : kInsideMargin, 0.25 * (hi[b] - lo[b]));
            if (ub < lo[b] + margin) {
              a = 1;
              target = lo[b] + margin;
            } else if (ub >= hi[b] - margin) {
              a = 1;
              target = hi[b] - margin;
            }
            changed = changed || (a != active[b]);
            active[b] = a;
            // hinge where violated (Huber-weighted: a boundary far outside its bracket is a path
            // error more often than a trajectory error, so it pulls with at most kHuber), and a
            // weak pull to the centre everywhere
            if (a != 0) {
              const double excess = std::fabs(ub - target);
              if (finePhase) {
                w = excess > kGrossViolation ? 0.0 : 1.0;
              } else {
                w = excess > kHuber ? kHuber / excess : 1.0;
              }
              if (w > 0.0) {
                ne.addSparse(rowIdx, rowVal, n, w, target - y0);
              }
            }
            ne.addSparse(rowIdx, rowVal, n, finePhase ? kMidWeightFine : kMidWeight, mid - y0);
          } else {
            ne.addSparse(rowIdx, rowVal, n, w, target - y0);
          }
        }
        if (finePhase) {
          // stay near the coarse solution: the fine phase only nudges the few rows still outside,
          // and the parameters those rows do not pin must not wander off
          ne.addProximal(coarseScaled, kFineProximal);
        }
        std::vector<double> sol;
        if (!ne.solve(sol)) {
          break;
        }
        for (int k = 0; k < d.nCols; ++k) {
          m.theta[static_cast<std::size_t>(k)] = sol[static_cast<std::size_t>(k)] / scale[static_cast<std::size_t>(k)];
        }
        // u from theta (bases evaluated on the same previous trajectory as the design)
        for (std::size_t b = 0; b < m.nBoundaries; ++b) {
          double x = m.refBase[b] + rowFixed[b] + m.uShift;
          for (std::size_t at = rowStart[b]; at < rowStart[b + 1]; ++at) {
            x += colVal[at] * m.theta[static_cast<std::size_t>(colIdx[at])];
          }
          u_[b] = x;
        }
        m.haveTheta = true;
        double worst = 0.0;
        for (std::size_t b = 0; b < m.nBoundaries; ++b) {
          worst = std::max(worst, std::fabs(u_[b] - static_cast<double>(m.path[b])));
        }
        if (!(worst < kMaxTrajectoryError)) {
          u_ = prevU;  // diverged (e.g. a degenerate basis): keep the previous trajectory
          break;
        }
        if (!changed && inner > 0) {
          if (finePhase) {
            break;
          }
          finePhase = true;
          std::fill(active.begin(), active.end(), 2);
          coarseScaled.resize(static_cast<std::size_t>(d.nCols));
          for (int k = 0; k < d.nCols; ++k) {
            coarseScaled[static_cast<std::size_t>(k)] =
                m.theta[static_cast<std::size_t>(k)] * scale[static_cast<std::size_t>(k)];
          }
        }
      }
      computeSpeed(m, u_, speed_);
    } else {
      computeTrajectory(m, d, u_, speed_);
      m.haveTheta = true;
    }
    // pulse offsets from the brackets: d_k <= u_b - a for the pulse passed, d_k > u_b - a - 1
    // for the next one (one pass; an interval per pulse)
    if (m.slots.fitOffsets) {
      std::vector<std::vector<double>> up(static_cast<std::size_t>(m.P)), dn(static_cast<std::size_t>(m.P));
      // with a debounce the path counts accepted edges: bracket the accepted pulse and the next
      // accepted one (the pulses the filter dropped between them say nothing about the boundary)
      const bool deb = m.slots.debounceSec > 0.0 && !m.acceptedBefore.empty();
      auto pulseOf = [&](std::int64_t which) -> std::int64_t {
        if (!deb || which < m.acceptedBase) {
          return which;
        }
        const auto k = static_cast<std::size_t>(which - m.acceptedBase);
        if (k < m.accepted.size()) {
          return m.accepted[k];
        }
        const std::int64_t beyond = static_cast<std::int64_t>(k - m.accepted.size());
        return m.accepted.empty() ? which : m.accepted.back() + 1 + beyond;
      };
      for (std::size_t b = 0; b < m.nBoundaries; ++b) {
        const std::int64_t a = pulseOf(m.path[b]);
        const std::int64_t a1 = pulseOf(m.path[b] + 1);
        const auto k0 = static_cast<std::size_t>(((a % m.P) + m.P) % m.P);
        const auto k1 = static_cast<std::size_t>(((a1 % m.P) + m.P) % m.P);
        up[k0].push_back(u_[b] - static_cast<double>(a));
        dn[k1].push_back(u_[b] - static_cast<double>(a1));
      }
      for (std::size_t k = 0; k < static_cast<std::size_t>(m.P); ++k) {
        double minUp = std::numeric_limits<double>::infinity();
        double maxDn = -std::numeric_limits<double>::infinity();
        for (double v : up[k]) {
          minUp = std::min(minUp, v);
        }
        for (double v : dn[k]) {
          maxDn = std::max(maxDn, v);
        }
        if (up[k].empty() && dn[k].empty()) {
          offsetErr_[k] = -1.0;
          continue;
        }
        if (up[k].empty() || dn[k].empty()) {
          // bounded on one side only: the nominal position if it is allowed, else just inside
          constexpr double kInside = 0.01;
          const double v = up[k].empty() ? std::max(0.0, maxDn + kInside) : std::min(0.0, minUp - kInside);
          offsets_[k] = std::clamp(v, -0.49, 0.49);
          offsetErr_[k] = 0.5;
          continue;
        }
        if (maxDn <= minUp) {
          offsets_[k] = 0.5 * (maxDn + minUp);
          offsetErr_[k] = (minUp - maxDn) / std::sqrt(12.0);
        } else {
          // inconsistent brackets (noise): the least-squares compromise, by bisection
          double a = maxDn;
          double bnd = minUp;
          if (a > bnd) {
            std::swap(a, bnd);
          }
          auto grad = [&](double x) {
            double gsum = 0.0;
            for (double v : up[k]) {
              gsum += std::max(0.0, x - v);
            }
            for (double v : dn[k]) {
              gsum -= std::max(0.0, v - x);
            }
            return gsum;
          };
          for (int i = 0; i < 60; ++i) {
            const double mid = 0.5 * (a + bnd);
            (grad(mid) > 0.0 ? bnd : a) = mid;
          }
          offsets_[k] = std::clamp(0.5 * (a + bnd), -0.49, 0.49);
          double viol = 0.0;
          std::size_t nv = 0;
          for (double v : up[k]) {
            if (offsets_[k] > v) {
              viol += (offsets_[k] - v) * (offsets_[k] - v);
              ++nv;
            }
          }
          for (double v : dn[k]) {
            if (v > offsets_[k]) {
              viol += (v - offsets_[k]) * (v - offsets_[k]);
              ++nv;
            }
          }
          offsetErr_[k] = nv > 0 ? std::sqrt(viol / static_cast<double>(nv)) : 0.0;
        }
      }
      // gauge: a common shift of every offset is the same as a shift of the wheel's phase, so
      // keep the offsets' mean at zero and move the trajectory with it
      double mean = 0.0;
      for (double v : offsets_) {
        mean += v;
      }
      mean /= static_cast<double>(m.P);
      for (double& v : offsets_) {
        v -= mean;
      }
      m.uShift -= mean;
      for (double& v : u_) {
        v -= mean;
      }
    }
    for (std::size_t b = 0; b < m.nBoundaries; ++b) {
      bracketResid_[b] = u_[b] - 0.5 * (g.pos(m.path[b]) + g.pos(m.path[b] + 1));
    }
    computeDebounce(m, g, u_);
    unwrapCounts(m, obs_, g, u_, true);
    // the most likely path under the new trajectory. For the structure fit the path must follow
    // the counts, not the model: a boundary the model misplaces is made cheaper (1e-3) than an
    // unexplained slip, so a slightly wrong phase shows up as a violated bracket that the next
    // hinge fit corrects, instead of being explained away by slips that keep the wrong phase.
    Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
    // deterministic annealing on a cold start: the path is first found with boundaries blurred
    // by a few tenths of a spacing, then sharper, so the fit does not lock onto the first
    // consistent-looking path (a hard 0/1 emission has many poor fixed points)
    em.annealSigma = (coldStart && it < static_cast<int>(kAnneal.size())) ? kAnneal[static_cast<std::size_t>(it)] : 0.0;
    lastPath = m.path;
    runViterbi(m, em, opt_.slipFloor);
    em.floor = opt_.emissionFloor;
    em.annealSigma = 0.0;
    ForwardOut fo;
    runForward(m, em, opt_.slipFloor, fo);
    const double ll = fo.logLik;
    if (ll > best.ll) {
      save(ll);
    }
    // converged when (almost) no boundary changes its pulse index any more: on a long log a
    // handful of boundaries may keep flipping between equally good brackets
    std::size_t changes = 0;
    if (lastPath.size() == m.path.size()) {
      for (std::size_t b = 0; b < m.path.size(); ++b) {
        changes += lastPath[b] != m.path[b] ? 1U : 0U;
      }
    } else {
      changes = m.path.size();
    }
    const bool same = static_cast<double>(changes) <= kPathChangeFraction * static_cast<double>(m.path.size());
    const bool annealing = coldStart && it < static_cast<int>(kAnneal.size());
    if (!annealing && same && std::fabs(ll - lastLl) <= kGainPerSample * static_cast<double>(m.nSamples) + 1e-9) {
      lastLl = ll;
      converged_ = true;
      break;
    }
    lastLl = ll;
  }
  if (best.ll > kNegInf && best.ll > lastLl) {
    m.theta = best.theta;
    offsets_ = best.offsets;
    offsetErr_ = best.offsetErr;
    u_ = best.u;
    speed_ = best.speed;
    bracketResid_ = best.resid;
    m.path = best.path;
    m.uShift = best.uShift;
    lastLl = best.ll;
    computeDebounce(m, g, u_);
    unwrapCounts(m, obs_, g, u_, true);
  }
  pushCoefficients(m, d);  // hand the fitted coefficients back to their terms
  return lastLl;
}

void Engine::referenceStart() {
  // the reference fixes the trajectory but for its phase: take the best of 32 phases (the raw
  // cumulative count would drift with every missed or spurious pulse)
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef, m.P);
  Geometry g{&offsets_, m.P};
  prepareSlips(m);
  // the reference plus the terms' current (or fixed) contributions, without the phase: a term
  // whose trajectory shift is being scanned (a clock drift, a speed offset) is then started
  // where its value puts it, not where the bare reference does
  std::vector<double> base = u_.size() == m.nBoundaries ? u_ : m.refBase;
  {
    const Design d = layout(m);
    if (static_cast<int>(m.theta.size()) == d.nCols) {
      const double phase = d.nAffine >= 1 ? m.theta[0] : 0.0;
      if (d.nAffine >= 1) {
        m.theta[0] = 0.0;
      }
      const double shift = m.uShift;
      m.uShift = 0.0;
      computeTrajectory(m, d, base, speed_);
      m.uShift = shift;
      if (d.nAffine >= 1) {
        m.theta[0] = phase;
      }
    } else {
      base = m.refBase;
    }
  }
  double bestLl = kNegInf;
  double bestPhase = 0.0;
  // the phase is scanned on the first kReferenceScanBoundaries boundaries (the reference and the
  // terms fix the rest of the trajectory; the structure fit then refines it on the whole log)
  const std::size_t allBoundaries = m.nBoundaries;
  m.nBoundaries = std::min(allBoundaries, kReferenceScanBoundaries);
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < 32; ++i) {
      const double ph = pass == 0 ? i / 32.0 : bestPhase + (i - 16) / 512.0;
      for (std::size_t b = 0; b < m.nBoundaries; ++b) {
        u_[b] = base[b] + ph;
      }
      deriveFromTrajectory(m, obs_, g, u_, speed_);
      Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
      ForwardOut fo;
      fo.abandonBelow = bestLl;  // only a better phase matters
      runForward(m, em, opt_.slipFloor, fo);
      if (fo.logLik > bestLl) {
        bestLl = fo.logLik;
        bestPhase = ph;
      }
    }
  }
  m.nBoundaries = allBoundaries;
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    u_[b] = base[b] + bestPhase;
  }
  {
    const Design d = layout(m);
    if (d.nAffine >= 1 && static_cast<int>(m.theta.size()) == d.nCols) {
      m.theta[0] = bestPhase - m.uShift;  // computeTrajectory() then gives u_ back
      m.startEvaluable = true;
    }
  }
  deriveFromTrajectory(m, obs_, g, u_, speed_);
  Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
  runViterbi(m, em, opt_.slipFloor);
  m.havePath = true;
  m.haveTheta = false;
}

double Engine::scoreTrajectory(double u0, double nuPerSec) {
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef, m.P);
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    u_[b] = u0 + nuPerSec * (m.tB[b] - m.tB[0]);
  }
  Geometry g{&offsets_, m.P};
  deriveFromTrajectory(m, obs_, g, u_, speed_);
  prepareSlips(m);
  Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
  ForwardOut fo;
  runForward(m, em, opt_.slipFloor, fo);
  return fo.logLik;
}

void Engine::seedTrajectory(double u0, double nuPerSec) {
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef, m.P);
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    u_[b] = u0 + nuPerSec * (m.tB[b] - m.tB[0]);
  }
  Geometry g{&offsets_, m.P};
  deriveFromTrajectory(m, obs_, g, u_, speed_);
  prepareSlips(m);
  Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
  runViterbi(m, em, opt_.slipFloor);
  m.havePath = true;
  m.haveTheta = false;
}

namespace {

/// Candidate counts per sample of a constant-speed wheel from the count sequence's spectrum.
/// The ideal counts floor(u0 + x n) - floor(u0 + x (n-1)) carry a sawtooth at f = frac(x)
/// cycles per sample and its harmonics k f (folded into 0..1/2), all of similar strength when f
/// is small; missed or spurious pulses do not move them, they only bias the mean count. So every
/// strong line is a candidate harmonic of f, and every candidate x = n + f or n + 1 - f within
/// reach of the mean count is returned, for the likelihood to choose.
std::vector<double> spectralCandidates(const std::vector<std::int64_t>& counts, std::size_t n) {
  n = std::min<std::size_t>(n, 1U << 14);
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean += static_cast<double>(counts[i]);
  }
  mean /= static_cast<double>(std::max<std::size_t>(n, 1));
  std::vector<double> out{mean};
  if (n < 64) {
    return out;
  }
  std::vector<double> x(n * 4, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<double>(counts[i]) - mean;
  }
  std::size_t m = 0;
  const std::vector<double> p = numeric::powerSpectrum(x, m);
  std::vector<std::pair<double, std::size_t>> peaks;
  for (std::size_t k = 2; k + 1 < p.size(); ++k) {
    if (p[k] > p[k - 1] && p[k] >= p[k + 1]) {
      peaks.emplace_back(p[k], k);
    }
  }
  std::sort(peaks.rbegin(), peaks.rend());
  const double reach = 0.35 * std::max(mean, 1.0) + 0.05;
  for (std::size_t i = 0; i < peaks.size() && i < 6; ++i) {
    const std::size_t k = peaks[i].second;
    // parabolic refinement of the peak position
    const double a = p[k - 1];
    const double b = p[k];
    const double c = p[k + 1];
    const double den = a - 2.0 * b + c;
    const double fp = (static_cast<double>(k) + (den < 0.0 ? 0.5 * (a - c) / den : 0.0)) / static_cast<double>(m);
    for (int h = 1; h <= 8; ++h) {
      for (int j = 0; j < h; ++j) {
        for (double sign : {1.0, -1.0}) {
          double f = (sign * fp + j) / h;
          f -= std::floor(f);
          for (int base = static_cast<int>(std::floor(mean - reach)) - 1;
               base <= static_cast<int>(std::ceil(mean + reach)); ++base) {
            const double cand = base + f;
            if (cand >= 0.0 && std::fabs(cand - mean) <= reach) {
              out.push_back(cand);
            }
          }
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(), [](double u, double v) { return std::fabs(u - v) < 1e-4; }), out.end());
  return out;
}

}  // namespace

void Engine::progressiveStart() {
  Impl& m = *impl_;
  std::size_t len = kProgressiveBlock;
  // the sub-fits carry the model's terms (a missed-pulse channel matters for the path)
  auto makeSub = [&](std::size_t n) {
    auto e = std::make_unique<Engine>(obs_.slice(0, n), opt_);
    e->setTerms(cloneTerms());
    return e;
  };
  auto sub = makeSub(len);
  {
    // two starts for the first block: the raw cumulative count, and the spectral speed with the
    // best of 32 phases; keep the better
    auto alt = makeSub(len);
    std::size_t first = m.nSamples;
    for (std::size_t i = 1; i < m.nBoundaries; ++i) {
      if (m.isReset[i] != 0) {
        first = std::min(first, i - 1);
        break;
      }
    }
    // every spectral candidate speed at 16 phases on the first block; the best by likelihood.
    // Fast wheels have thousands of candidates (every harmonic reading at every whole count
    // within reach): they are first ranked at 4 phases on the first 64 samples, and only the
    // best kept for the full scoring.
    std::vector<double> cands = spectralCandidates(m.countsEff, first);
    constexpr std::size_t kKeep = 48;
    constexpr std::size_t kShort = 64;
    if (cands.size() > kKeep && len > 2 * kShort) {
      auto shortSub = makeSub(kShort);
      std::vector<std::pair<double, double>> ranked;  // (score, candidate)
      ranked.reserve(cands.size());
      for (double cand : cands) {
        double best = kNegInf;
        for (int i = 0; i < 4; ++i) {
          best = std::max(best, shortSub->scoreTrajectory(i / 4.0 + 0.125, cand / m.ts));
        }
        ranked.emplace_back(best, cand);
      }
      std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      std::vector<double> kept;
      for (std::size_t i = 0; i < ranked.size() && kept.size() < kKeep; ++i) {
        kept.push_back(ranked[i].second);
      }
      cands = kept;
    }
    double bestLl = kNegInf;
    double bestPhase = 0.0;
    double x = cands.front();
    for (double cand : cands) {
      for (int i = 0; i < 16; ++i) {
        const double ph = i / 16.0;
        const double ll = alt->scoreTrajectory(ph, cand / m.ts);
        if (ll > bestLl) {
          bestLl = ll;
          bestPhase = ph;
          x = cand;
        }
      }
    }
    alt->seedTrajectory(bestPhase, x / m.ts);
    const double llAlt = alt->refitStructure();
    const double llRaw = sub->refitStructure();
    if (llAlt > llRaw) {
      sub = std::move(alt);
    }
  }
  while (len < m.nSamples) {
    const auto& su = sub->u_;
    const Impl& sm = *sub->impl_;
    const double nu = (su.back() - su.front()) / (sm.tB.back() - sm.tB.front());
    const double u0 = su.front();
    len = std::min(m.nSamples, len * 4);
    if (len >= m.nSamples) {
      seedTrajectory(u0, nu);
      return;
    }
    auto next = makeSub(len);
    next->seedTrajectory(u0, nu);
    next->refitStructure();
    sub = std::move(next);
  }
  seedTrajectory(sub->u_.front(),
                 (sub->u_.back() - sub->u_.front()) / (sub->impl_->tB.back() - sub->impl_->tB.front()));
}

bool Engine::refreshFitted() {
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef, m.P);
  const Design d = layout(m);
  if (!m.haveTheta || static_cast<int>(m.theta.size()) != d.nCols) {
    return false;
  }
  pullCoefficients(m, d);
  computeTrajectory(m, d, u_, speed_);
  Geometry g{&offsets_, m.P};
  computeDebounce(m, g, u_);
  unwrapCounts(m, obs_, g, u_, true);
  prepareSlips(m);
  return true;
}

void Engine::refresh() {
  if (!refreshFitted()) {
    refitStructure();
  }
}

double Engine::logLikelihood() {
  if (!refreshFitted()) {
    return refitStructure();
  }
  Impl& m = *impl_;
  Geometry g{&offsets_, m.P};
  Emission em{&m, g, &u_, &speed_, opt_.emissionFloor};
  ForwardOut fo;
  runForward(m, em, opt_.slipFloor, fo);
  return fo.logLik;
}

void Engine::fitAll() {
  // the structure fit alternates path and trajectory; repeat it while it still gains, so that
  // a model is compared at its best and not at the first fixed point it reached
  double ll = refitStructure();
  for (int i = 0; i < kFitAllRefits && !converged_; ++i) {
    const double next = refitStructure();
    if (!(next > ll + kGainPerSample * static_cast<double>(obs_.size()))) {
      break;
    }
    ll = next;
  }
  // a second round only helps when terms interact (each refits with the others' new values)
  std::size_t free = 0;
  for (const auto& t : terms_) {
    free += (t->fixed() || t->fittedByStructure()) ? 0U : 1U;
  }
  if (free == 0) {
    return;  // the structure fit above already fitted everything
  }
  const int rounds = free > 1 ? 2 : 1;
  for (int round = 0; round < rounds; ++round) {
    for (auto& t : terms_) {
      if (!t->fixed() && !t->fittedByStructure()) {
        t->fit(*this);
      }
    }
    ll = refitStructure();
    for (int i = 0; i < kFitAllRoundRefits && !converged_; ++i) {
      const double next = refitStructure();
      if (!(next > ll + kGainPerSample * static_cast<double>(obs_.size()))) {
        break;
      }
      ll = next;
    }
  }
}

Evaluation Engine::evaluate(bool withNoiseFloor) {
  Impl& m = *impl_;
  Evaluation ev;
  refresh();  // trajectory, debounce, unwrap and slips of the current parameters
  Geometry g{&offsets_, m.P};
  Emission em{&m, g, &u_, &speed_, opt_.emissionFloor};
  runViterbi(m, em, opt_.slipFloor);
  ev.nll.assign(m.nSamples, 0.0);
  std::vector<double> ent;
  ForwardOut fo;
  fo.nll = &ev.nll;
  if (withNoiseFloor) {
    ent.assign(m.nSamples, 0.0);
    fo.entropy = &ent;
  }
  runForward(m, em, opt_.slipFloor, fo);
  ev.logLikelihood = fo.logLik;
  const double n = static_cast<double>(std::max<std::size_t>(m.nSamples, 1));
  ev.meanNll = -fo.logLik / n;
  std::size_t outside = 0;
  for (double x : ev.nll) {
    outside += x > std::log(1000.0) ? 1U : 0U;
  }
  ev.outsideFraction = static_cast<double>(outside) / n;
  if (withNoiseFloor) {
    double s = 0.0;
    for (double x : ent) {
      s += x;
    }
    ev.noiseFloor = s / n;
    ev.entropy = std::move(ent);
  }
  ev.predicted.resize(m.nSamples);
  ev.truePulses.resize(m.nSamples);
  ev.slip.resize(m.nSamples);
  ev.expectedSlip.assign(m.nSamples, 0.0);
  std::vector<double> slipCache;  // expected |delta| by true pulses
  if (m.nSamples > 0) {
    ev.pathStart = m.path[m.sampleEnd[0] - 1];
    ev.predictedStart = em.predicted(m.sampleEnd[0] - 1);
    ev.startAngle = u_[m.sampleEnd[0] - 1];
  }
  ev.pulseIndex.resize(m.nSamples);
  ev.predictedPulses.resize(m.nSamples);
  ev.phiRemFrac.resize(m.nSamples);
  ev.speedRpm.resize(m.nSamples);
  ev.revolutions.resize(m.nSamples);
  for (std::size_t i = 0; i < m.nSamples; ++i) {
    const std::size_t e = m.sampleEnd[i];
    const std::int64_t mTrue = em.predicted(e) - em.predicted(e - 1);
    const double ed = expectedDelta(m, std::max<std::int64_t>(mTrue, 0), opt_.slipFloor);
    double pred = static_cast<double>(mTrue) - ed;
    if (m.slots.counterBits > 0 && m.slots.counterBits < 62) {
      const auto mod = static_cast<double>(std::int64_t{1} << m.slots.counterBits);
      pred = std::fmod(pred, mod);
    }
    ev.predicted[i] = pred;
    ev.pulseIndex[i] = ((em.predicted(e) % m.P) + m.P) % m.P;
    ev.predictedPulses[i] = mTrue;
    const double du = u_[e] - u_[e - 1];
    ev.phiRemFrac[i] = du - std::floor(du);
    ev.speedRpm[i] = speed_[e] * 60.0 / m.P;
    ev.revolutions[i] = u_[e] / m.P;
    ev.truePulses[i] = m.path[e] - m.path[e - 1];
    ev.slip[i] = ev.truePulses[i] - m.countsEff[i];
    if (!m.slots.slips.empty()) {
      const auto c = static_cast<std::size_t>(std::max<std::int64_t>(ev.truePulses[i], 0));
      if (c >= slipCache.size()) {
        slipCache.resize(c + 1, -1.0);
      }
      if (slipCache[c] < 0.0) {
        slipCache[c] = expectedAbsSlip(m, static_cast<std::int64_t>(c));
      }
      ev.expectedSlip[i] = slipCache[c];
    }
  }
  return ev;
}

void Engine::slipCounts(std::int64_t& lost, std::int64_t& extra) const {
  const Impl& m = *impl_;
  lost = 0;
  extra = 0;
  if (m.path.size() != m.nBoundaries) {
    return;
  }
  for (std::size_t n = 0; n < m.nSamples; ++n) {
    const std::size_t e = m.sampleEnd[n];
    const std::int64_t delta = (m.path[e] - m.path[e - 1]) - m.countsEff[n];
    (delta > 0 ? lost : extra) += std::abs(delta);
  }
}

double Engine::truePulses() const {
  const Impl& m = *impl_;
  double s = 0.0;
  if (m.path.size() != m.nBoundaries) {
    return 0.0;
  }
  for (std::size_t n = 0; n < m.nSamples; ++n) {
    const std::size_t e = m.sampleEnd[n];
    s += static_cast<double>(m.path[e] - m.path[e - 1]);
  }
  return s;
}

}  // namespace rwtacho::analysis
