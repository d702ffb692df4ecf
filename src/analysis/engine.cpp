// The analysis engine (include/rwtacho/analysis/engine.hpp).
#include "rwtacho/analysis/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/numeric/fft.hpp"
#include "rwtacho/numeric/linalg.hpp"

namespace rwtacho::analysis {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr int kBaseHalfWidth = 3;       // states either side of the predicted pulse index
// The hinge targets a point this far inside each bracket (pulse spacings): the squared hinge then
// weighs a bracket violated by a hair as much as a real one, so many boundaries just outside their
// bracket (a categorical error: a wrong count) outweigh a few gross outliers (path errors).
constexpr double kInsideMargin = 0.02;
constexpr double kFineMargin = 1e-6;      // the fine phase: just inside the half-open bracket
constexpr double kGrossViolation = 0.25;  // the fine phase ignores rows this far outside
constexpr double kMidWeight = 1e-6;     // weight of "stay near the bracket centre" in the hinge fit (tiny: it only picks a point inside the feasible set)
constexpr double kGapFactor = 1.5;      // a time step above 1.5 Ts is a gap (lost samples)
constexpr double kStructureEmissionFloor = 1e-3;  // see refitStructure()
constexpr double kHuber = 0.05;
constexpr std::size_t kProgressiveBlock = 256;
constexpr double kMaxPulsesPerSampleWalk = 1e6;  // a trajectory this fast is broken: do not walk it
constexpr double kMaxTrajectoryError = 1e4;      // pulses between u and the path: a diverged fit  // samples of the first block of progressiveStart()         // pulse spacings: the hinge fit's robust threshold

double normalCdf(double z) { return 0.5 * std::erfc(-z * 0.70710678118654752); }
}  // namespace

Observations Observations::slice(std::size_t first, std::size_t n) const {
  Observations o;
  o.pulsesPerRev = pulsesPerRev;
  o.tsSec = tsSec;
  const std::size_t end = std::min(size(), first + n);
  o.t.assign(t.begin() + static_cast<std::ptrdiff_t>(first), t.begin() + static_cast<std::ptrdiff_t>(end));
  o.counts.assign(counts.begin() + static_cast<std::ptrdiff_t>(first), counts.begin() + static_cast<std::ptrdiff_t>(end));
  if (hasRef()) {
    o.refRpm.assign(refRpm.begin() + static_cast<std::ptrdiff_t>(first), refRpm.begin() + static_cast<std::ptrdiff_t>(end));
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
  std::vector<std::size_t> sampleEnd;  // boundary index at the end of sample n
  std::vector<char> isReset;           // boundary starts a segment (no count leads into it)
  std::vector<double> tB;              // nominal time of each boundary
  std::vector<double> refBase;         // integrated |ref_rpm| in pulse spacings (0 without ref)
  std::vector<double> nominalSpeed;    // |ref_rpm| in spacings/s, or the mean count rate
  std::vector<std::int64_t> countsEff; // counts after the counter model (unwrapped)
  int P = 0;
  double ts = 0.0;
  bool hasRef = false;

  // ---- model ----
  effects::ModelSlots slots;
  std::vector<double> theta;           // linear trajectory parameters
  int nAffine = 0;                     // 0, 1 (phase) or 2 (phase, speed)
  double tCentre = 0.0;
  double tScale = 1.0;
  double uShift = 0.0;                 // fixes the gauge between pulse offsets and phase
  std::vector<std::int64_t> path;      // most likely A_b
  bool havePath = false;
  bool haveTheta = false;

  // ---- debounce (accepted pulses) ----
  std::vector<std::int64_t> accepted;  // pulse indices j of accepted edges, increasing
  std::vector<std::int64_t> acceptedBefore;  // per boundary: number of accepted edges <= u_b, minus 1
  std::int64_t acceptedBase = 0;       // j index of the first candidate pulse

  // ---- slip pmf cache ----
  int deltaHalf = kBaseHalfWidth;
  std::unordered_map<std::int64_t, std::vector<double>> pmfCache;

  // Viterbi storage
  std::vector<std::int64_t> winLo;
  std::vector<std::uint16_t> back;  // per boundary * maxWin
  int maxWin = 0;
};

Engine::Engine(const Observations& obs, EngineOptions opt) : obs_(obs), opt_(opt), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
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
                  bool hasRef) {
  slots = effects::ModelSlots{};
  slots.hasReference = hasRef;
  for (const auto& t : terms) {
    t->contribute(slots);
  }
}

}  // namespace

int Engine::degreesOfFreedom() const {
  rebuildSlots(terms_, const_cast<Engine*>(this)->impl_->slots, obs_.hasRef());
  const effects::ModelSlots& s = impl_->slots;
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
    const std::int64_t k = ((j % P) + P) % P;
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

  std::int64_t predicted(std::size_t b) const {
    if (m->slots.debounceSec > 0.0 && !m->acceptedBefore.empty()) {
      return m->acceptedBefore[b];
    }
    return g.index((*u)[b]);
  }
  // probability that A_b = a (before the floor)
  double prob(std::size_t b, std::int64_t a) const {
    const double sigT2 = m->slots.coherentJitterSec * m->slots.coherentJitterSec +
                         m->slots.edgeJitterSec * m->slots.edgeJitterSec;
    if (m->slots.debounceSec > 0.0 && !m->acceptedBefore.empty()) {
      return a == m->acceptedBefore[b] ? 1.0 : 0.0;
    }
    const double ub = (*u)[b];
    if (sigT2 <= 0.0) {
      return g.index(ub) == a ? 1.0 : 0.0;
    }
    const double sig = std::sqrt(sigT2) * std::fabs((*speed)[b]);
    if (sig < 1e-9) {
      return g.index(ub) == a ? 1.0 : 0.0;
    }
    if (m->slots.edgeJitterSec > 0.0 && m->slots.coherentJitterSec <= 0.0) {
      // each pulse independently: A = (#pulses whose jittered position <= u) - 1 + base
      const auto span = static_cast<std::int64_t>(std::ceil(7.0 * sig)) + 2;
      const std::int64_t c = g.index(ub);
      const std::int64_t first = c - span;
      const std::int64_t last = c + span;
      const auto n = static_cast<std::size_t>(last - first + 1);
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
      // A = (first - 1) + (#counted among first..last)
      const std::int64_t k = a - (first - 1);
      return (k >= 0 && static_cast<std::size_t>(k) <= n) ? dp[static_cast<std::size_t>(k)] : 0.0;
    }
    return normalCdf((g.pos(a + 1) - ub) / sig) - normalCdf((g.pos(a) - ub) / sig);
  }
  double operator()(std::size_t b, std::int64_t a) const { return std::max(prob(b, a), floor); }
};

}  // namespace

static const std::vector<double>& slipPmf(Engine::Impl& m, std::int64_t truePulses, double slipFloor) {
  auto it = m.pmfCache.find(truePulses);
  if (it != m.pmfCache.end()) {
    return it->second;
  }
  const int h = m.deltaHalf;
  std::vector<double> pmf(static_cast<std::size_t>(2 * h + 1), 0.0);
  pmf[static_cast<std::size_t>(h)] = 1.0;
  std::vector<double> one(pmf.size());
  std::vector<double> conv(pmf.size());
  for (const auto* ch : m.slots.slips) {
    std::fill(one.begin(), one.end(), 0.0);
    ch->deltaPmf(truePulses, m.ts, h, one.data());
    std::fill(conv.begin(), conv.end(), 0.0);
    for (int i = -h; i <= h; ++i) {
      const double a = pmf[static_cast<std::size_t>(i + h)];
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
    pmf.swap(conv);
  }
  // floor: an unexplained slip of up to kBaseHalfWidth pulses either way
  const double keep = 1.0 - slipFloor * 2.0 * kBaseHalfWidth;
  for (int i = -h; i <= h; ++i) {
    double& p = pmf[static_cast<std::size_t>(i + h)];
    p = keep * p + ((i != 0 && std::abs(i) <= kBaseHalfWidth) ? slipFloor : 0.0);
  }
  return m.pmfCache.emplace(truePulses, std::move(pmf)).first->second;
}

namespace {

struct ForwardOut {
  double logLik = 0.0;
  std::vector<double>* nll = nullptr;       // per sample
  std::vector<double>* entropy = nullptr;   // per sample predictive entropy
};

}  // namespace

static void prepareSlips(Engine::Impl& m) {
  m.pmfCache.clear();
  double spread = 0.0;
  std::int64_t maxCount = 0;
  for (auto c : m.countsEff) {
    maxCount = std::max(maxCount, c);
  }
  for (const auto* ch : m.slots.slips) {
    spread += ch->deltaSpread(maxCount + 2, m.ts);
  }
  m.deltaHalf = kBaseHalfWidth + static_cast<int>(std::ceil(5.0 * spread));
}

static double expectedDelta(Engine::Impl& m, std::int64_t c, double slipFloor) {
  if (m.slots.slips.empty()) {
    return 0.0;
  }
  const std::vector<double>& pmf = slipPmf(m, c, slipFloor);
  double e = 0.0;
  for (int i = -m.deltaHalf; i <= m.deltaHalf; ++i) {
    e += i * pmf[static_cast<std::size_t>(i + m.deltaHalf)];
  }
  return e;
}

static void runForward(Engine::Impl& m, const Emission& em, double slipFloor, ForwardOut& out) {
  const std::size_t B = m.nBoundaries;
  const int H = m.deltaHalf;
  const int win = 2 * H + 1;
  std::vector<double> prev(static_cast<std::size_t>(win), 0.0);
  std::vector<double> cur(static_cast<std::size_t>(win), 0.0);
  std::int64_t prevLo = 0;
  out.logLik = 0.0;
  std::size_t sample = 0;
  for (std::size_t b = 0; b < B; ++b) {
    if (m.isReset[b] != 0) {
      const std::int64_t centre = em.predicted(b);
      const std::int64_t lo = centre - H;
      double sum = 0.0;
      for (int i = 0; i < win; ++i) {
        const double e = em(b, lo + i);
        cur[static_cast<std::size_t>(i)] = e;
        sum += e;
      }
      for (double& x : cur) {
        x /= sum;
      }
      prevLo = lo;
      prev.swap(cur);
      continue;
    }
    const std::int64_t c = m.countsEff[sample];
    // centre the window on the most likely previous state advanced by the count
    int best = 0;
    for (int i = 1; i < win; ++i) {
      if (prev[static_cast<std::size_t>(i)] > prev[static_cast<std::size_t>(best)]) {
        best = i;
      }
    }
    const double ed = expectedDelta(m, c, slipFloor);
    const std::int64_t centre = prevLo + best + c + static_cast<std::int64_t>(std::llround(ed));
    const std::int64_t lo = centre - H;
    {
      double sum = 0.0;
      for (int i = 0; i < win; ++i) {
        const std::int64_t a = lo + i;
        double acc = 0.0;
        for (int j = 0; j < win; ++j) {
          const double pj = prev[static_cast<std::size_t>(j)];
          if (pj <= 0.0) {
            continue;
          }
          const std::int64_t mTrue = a - (prevLo + j);
          if (mTrue < 0) {
            continue;
          }
          const std::int64_t delta = mTrue - c;
          if (delta < -H || delta > H) {
            continue;
          }
          acc += pj * slipPmf(m, mTrue, slipFloor)[static_cast<std::size_t>(delta + H)];
        }
        cur[static_cast<std::size_t>(i)] = acc * em(b, a);
        sum += cur[static_cast<std::size_t>(i)];
      }
      if (out.entropy != nullptr) {
        // predictive distribution of the logged count: p(c') for c' near c
        double h = 0.0;
        double total = 0.0;
        std::vector<double> pc(static_cast<std::size_t>(win), 0.0);
        for (int dc = -H; dc <= H; ++dc) {
          const std::int64_t cc = c + dc;
          if (cc < 0) {
            continue;
          }
          double pcc = 0.0;
          for (int j = 0; j < win; ++j) {
            const double pj = prev[static_cast<std::size_t>(j)];
            if (pj <= 1e-12) {
              continue;
            }
            for (int dd = -H; dd <= H; ++dd) {
              const std::int64_t mTrue = cc + dd;
              if (mTrue < 0) {
                continue;
              }
              const double tp = slipPmf(m, mTrue, slipFloor)[static_cast<std::size_t>(dd + H)];
              if (tp <= 1e-12) {
                continue;
              }
              pcc += pj * tp * em(b, prevLo + j + mTrue);
            }
          }
          pc[static_cast<std::size_t>(dc + H)] = pcc;
          total += pcc;
        }
        for (double p : pc) {
          if (p > 0.0 && total > 0.0) {
            const double q = p / total;
            h -= q * std::log(q);
          }
        }
        (*out.entropy)[sample] = h;
      }
      if (!(sum > 0.0)) {
        sum = 1e-300;
      }
      out.logLik += std::log(sum);
      if (out.nll != nullptr) {
        (*out.nll)[sample] = -std::log(sum);
      }
      for (double& x : cur) {
        x /= sum;
      }
    }
    prevLo = lo;
    prev.swap(cur);
    ++sample;
  }
}

// Viterbi with explicit end-state handling per segment.
static void runViterbi(Engine::Impl& m, const Emission& em, double slipFloor) {
  const std::size_t B = m.nBoundaries;
  const int H = m.deltaHalf;
  const int win = 2 * H + 1;
  m.winLo.assign(B, 0);
  m.maxWin = win;
  m.back.assign(B * static_cast<std::size_t>(win), 0);
  m.path.assign(B, 0);
  std::vector<double> prev(static_cast<std::size_t>(win), kNegInf);
  std::vector<double> cur(static_cast<std::size_t>(win), kNegInf);
  std::int64_t prevLo = 0;
  std::size_t sample = 0;
  std::size_t segStart = 0;
  auto finishSegment = [&](std::size_t endB) {
    // backtrack from the best state of boundary endB down to segStart
    int best = 0;
    for (int i = 1; i < win; ++i) {
      if (prev[static_cast<std::size_t>(i)] > prev[static_cast<std::size_t>(best)]) {
        best = i;
      }
    }
    int s = best;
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
      const std::int64_t lo = em.predicted(b) - H;
      for (int i = 0; i < win; ++i) {
        cur[static_cast<std::size_t>(i)] = std::log(em(b, lo + i));
      }
      m.winLo[b] = lo;
      prevLo = lo;
      prev.swap(cur);
      continue;
    }
    const std::int64_t c = m.countsEff[sample];
    int best = 0;
    for (int i = 1; i < win; ++i) {
      if (prev[static_cast<std::size_t>(i)] > prev[static_cast<std::size_t>(best)]) {
        best = i;
      }
    }
    const double ed = expectedDelta(m, c, slipFloor);
    const std::int64_t lo = prevLo + best + c + static_cast<std::int64_t>(std::llround(ed)) - H;
    for (int i = 0; i < win; ++i) {
      const std::int64_t a = lo + i;
      double bestV = kNegInf;
      int bestJ = best;
      for (int j = 0; j < win; ++j) {
        const double pj = prev[static_cast<std::size_t>(j)];
        if (pj == kNegInf) {
          continue;
        }
        const std::int64_t mTrue = a - (prevLo + j);
        const std::int64_t delta = mTrue - c;
        if (mTrue < 0 || delta < -H || delta > H) {
          continue;
        }
        const double tp = slipPmf(m, mTrue, slipFloor)[static_cast<std::size_t>(delta + H)];
        if (tp <= 0.0) {
          continue;
        }
        const double v = pj + std::log(tp);
        if (v > bestV) {
          bestV = v;
          bestJ = j;
        }
      }
      cur[static_cast<std::size_t>(i)] = bestV == kNegInf ? kNegInf : bestV + std::log(em(b, a));
      m.back[b * static_cast<std::size_t>(win) + static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(bestJ);
    }
    m.winLo[b] = lo;
    // renormalise in log space to keep the numbers small
    double mx = kNegInf;
    for (double v : cur) {
      mx = std::max(mx, v);
    }
    if (mx != kNegInf) {
      for (double& v : cur) {
        v -= mx;
      }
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
  std::int64_t acceptedCount = 0;  // accepted edges so far (index of the last one = count - 1)
  double lastT = -std::numeric_limits<double>::infinity();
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
        for (; g.pos(j) <= u1; ++j) {
          const double te = t0 + (g.pos(j) - u0) / (u1 - u0) * (t1 - t0);
          if (te - lastT >= tau) {
            lastT = te;
            m.accepted.push_back(j);
            ++acceptedCount;
          }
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

double Engine::refitStructureQuick(int iterations) {
  const int saved = opt_.maxStructureIterations;
  opt_.maxStructureIterations = std::max(1, iterations);
  const double ll = refitStructure();
  opt_.maxStructureIterations = saved;
  return ll;
}

double Engine::refitStructure() {
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef);
  const Design d = layout(m);
  if (!m.haveTheta || static_cast<int>(m.theta.size()) != d.nCols || m.nAffine != d.nAffine) {
    // a new layout: start from a centre fit to the current path (kept: it is the previous
    // model's most likely path, a far better start than the raw cumulative count)
    m.theta.assign(static_cast<std::size_t>(d.nCols), 0.0);
    m.nAffine = d.nAffine;
    m.haveTheta = false;
  }
  // pull the terms' current coefficients into theta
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
    if (!m.hasRef && d.nAffine == 2 && m.nSamples > 2 * kProgressiveBlock && terms_.empty()) {
      progressiveStart();
    } else if (m.hasRef) {
      referenceStart();
    } else {
      initialPath(m);
    }
  }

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
  const int iterations = std::max(1, opt_.maxStructureIterations);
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
      effects::BasisContext ctx{m.nBoundaries, m.tB.data(), prevU.data(), speed_.data(), m.nominalSpeed.data(), m.P, m.ts};
      for (const auto* basis : m.slots.bases) {
        basis->prepare(ctx);
      }
      // column scales
      std::vector<double> scale(static_cast<std::size_t>(d.nCols), 0.0);
      for (std::size_t b = 0; b < m.nBoundaries; ++b) {
        const int n = designRow(m, d, ctx, b, idx.data(), val.data());
        for (int k = 0; k < n; ++k) {
          double& s = scale[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
          s = std::max(s, std::fabs(val[static_cast<std::size_t>(k)]));
        }
      }
      for (double& s : scale) {
        s = s > 0.0 ? s : 1.0;
      }
      std::vector<char> active(m.nBoundaries, 2);  // 2: unknown yet
      const bool first = !m.haveTheta;
      // Two phases. Coarse: a margin of kInsideMargin and Huber weights, robust to the path's
      // errors and decisive between many rows just outside and a few far outside. Fine: a hair's
      // margin with the gross rows (path errors, fixed by the next Viterbi pass) left out, so
      // every row that can be inside ends inside: a bracket is a yes/no constraint.
      bool finePhase = false;
      for (int inner = 0; inner < 60; ++inner) {
        numeric::NormalEquations ne(d.nCols);
        bool changed = false;
        for (std::size_t b = 0; b < m.nBoundaries; ++b) {
          double fixedPart = 0.0;
          const int n = designRow(m, d, ctx, b, idx.data(), val.data(), &fixedPart);
          for (int k = 0; k < n; ++k) {
            val[static_cast<std::size_t>(k)] /= scale[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
          }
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
                ne.addSparse(idx.data(), val.data(), n, w, target - y0);
              }
            }
            ne.addSparse(idx.data(), val.data(), n, kMidWeight, mid - y0);
          } else {
            ne.addSparse(idx.data(), val.data(), n, w, target - y0);
          }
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
          double fixedPart = 0.0;
          const int n = designRow(m, d, ctx, b, idx.data(), val.data(), &fixedPart);
          double x = m.refBase[b] + fixedPart + m.uShift;
          for (int k = 0; k < n; ++k) {
            x += val[static_cast<std::size_t>(k)] * m.theta[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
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
      for (std::size_t b = 0; b < m.nBoundaries; ++b) {
        const std::int64_t a = m.path[b];
        const auto k0 = static_cast<std::size_t>(((a % m.P) + m.P) % m.P);
        const auto k1 = static_cast<std::size_t>((((a + 1) % m.P) + m.P) % m.P);
        up[k0].push_back(u_[b] - static_cast<double>(a));
        dn[k1].push_back(u_[b] - static_cast<double>(a) - 1.0);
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
    lastPath = m.path;
    runViterbi(m, em, opt_.slipFloor);
    em.floor = opt_.emissionFloor;
    ForwardOut fo;
    runForward(m, em, opt_.slipFloor, fo);
    const double ll = fo.logLik;
    if (ll > best.ll) {
      save(ll);
    }
    const bool same = lastPath == m.path;
    if (same && std::fabs(ll - lastLl) <= 1e-9 * std::fabs(ll) + 1e-9) {
      lastLl = ll;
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
  // hand the fitted coefficients back to their terms
  for (std::size_t i = 0; i < m.slots.bases.size(); ++i) {
    std::vector<double>* c = m.slots.coefficients[i];
    if (c != nullptr && d.basisOffset[i] >= 0) {
      c->assign(m.theta.begin() + d.basisOffset[i], m.theta.begin() + d.basisOffset[i] + m.slots.bases[i]->size());
    }
  }
  return lastLl;
}

void Engine::referenceStart() {
  // the reference fixes the trajectory but for its phase: take the best of 32 phases (the raw
  // cumulative count would drift with every missed or spurious pulse)
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef);
  Geometry g{&offsets_, m.P};
  prepareSlips(m);
  double bestLl = kNegInf;
  double bestPhase = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < 32; ++i) {
      const double ph = pass == 0 ? i / 32.0 : bestPhase + (i - 16) / 512.0;
      for (std::size_t b = 0; b < m.nBoundaries; ++b) {
        u_[b] = m.refBase[b] + ph;
      }
      computeSpeed(m, u_, speed_);
      unwrapCounts(m, obs_, g, u_, true);
      Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
      ForwardOut fo;
      runForward(m, em, opt_.slipFloor, fo);
      if (fo.logLik > bestLl) {
        bestLl = fo.logLik;
        bestPhase = ph;
      }
    }
  }
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    u_[b] = m.refBase[b] + bestPhase;
  }
  computeSpeed(m, u_, speed_);
  unwrapCounts(m, obs_, g, u_, true);
  Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
  runViterbi(m, em, opt_.slipFloor);
  m.havePath = true;
  m.haveTheta = false;
}

void Engine::seedTrajectory(double u0, double nuPerSec) {
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef);
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    u_[b] = u0 + nuPerSec * (m.tB[b] - m.tB[0]);
  }
  computeSpeed(m, u_, speed_);
  Geometry g{&offsets_, m.P};
  unwrapCounts(m, obs_, g, u_, true);
  prepareSlips(m);
  Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
  runViterbi(m, em, opt_.slipFloor);
  m.havePath = true;
  m.haveTheta = false;
}

namespace {

/// Counts per sample of a constant-speed wheel from the count sequence's strongest line: the
/// ideal counts floor(u0 + x n) - floor(u0 + x (n-1)) carry a sawtooth at frac(x) cycles per
/// sample, which missed or spurious pulses do not move (they only shift the mean). The mean count
/// picks which of n + f and n + 1 - f it is.
double spectralCountsPerSample(const std::vector<std::int64_t>& counts, std::size_t n) {
  n = std::min<std::size_t>(n, 1U << 16);
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean += static_cast<double>(counts[i]);
  }
  mean /= static_cast<double>(std::max<std::size_t>(n, 1));
  if (n < 64) {
    return mean;
  }
  std::vector<double> x(n * 8, 0.0);  // zero padding: 8 bins per 1/n for the peak position
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<double>(counts[i]) - mean;
  }
  std::size_t m = 0;
  const std::vector<double> p = numeric::powerSpectrum(x, m);
  const std::size_t kMin = std::max<std::size_t>(2, (4 * m) / n);  // skip the lowest frequencies
  std::size_t best = 0;
  for (std::size_t k = kMin; k < p.size(); ++k) {
    if (best == 0 || p[k] > p[best]) {
      best = k;
    }
  }
  if (best == 0 || best + 1 >= p.size()) {
    return mean;
  }
  // parabolic refinement of the peak
  const double a = p[best - 1];
  const double b = p[best];
  const double c = p[best + 1];
  const double den = a - 2.0 * b + c;
  const double shift = den < 0.0 ? 0.5 * (a - c) / den : 0.0;
  const double f = (static_cast<double>(best) + shift) / static_cast<double>(m);
  double bestX = mean;
  double bestD = INFINITY;
  for (int k = static_cast<int>(std::floor(mean)) - 1; k <= static_cast<int>(std::floor(mean)) + 1; ++k) {
    for (double cand : {k + f, k + 1.0 - f}) {
      if (cand >= 0.0 && std::fabs(cand - mean) < bestD) {
        bestD = std::fabs(cand - mean);
        bestX = cand;
      }
    }
  }
  return bestX;
}

}  // namespace

void Engine::progressiveStart() {
  Impl& m = *impl_;
  std::size_t len = kProgressiveBlock;
  auto sub = std::make_unique<Engine>(obs_.slice(0, len), opt_);
  {
    // two starts for the first block: the raw cumulative count, and the spectral speed with the
    // best of 32 phases; keep the better
    auto alt = std::make_unique<Engine>(obs_.slice(0, len), opt_);
    std::size_t first = m.nSamples;
    for (std::size_t i = 1; i < m.nBoundaries; ++i) {
      if (m.isReset[i] != 0) {
        first = std::min(first, i - 1);
        break;
      }
    }
    const double x = spectralCountsPerSample(m.countsEff, first);
    double bestLl = kNegInf;
    double bestPhase = 0.0;
    for (int i = 0; i < 32; ++i) {
      const double ph = i / 32.0;
      alt->seedTrajectory(ph, x / m.ts);
      const double ll = alt->logLikelihood();
      if (ll > bestLl) {
        bestLl = ll;
        bestPhase = ph;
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
    auto next = std::make_unique<Engine>(obs_.slice(0, len), opt_);
    next->seedTrajectory(u0, nu);
    next->refitStructure();
    sub = std::move(next);
  }
  seedTrajectory(sub->u_.front(), (sub->u_.back() - sub->u_.front()) / (sub->impl_->tB.back() - sub->impl_->tB.front()));
}

double Engine::logLikelihood() {
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef);
  if (!m.haveTheta) {
    return refitStructure();
  }
  const Design d = layout(m);
  if (static_cast<int>(m.theta.size()) != d.nCols) {
    return refitStructure();
  }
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
  computeTrajectory(m, d, u_, speed_);
  Geometry g{&offsets_, m.P};
  computeDebounce(m, g, u_);
  unwrapCounts(m, obs_, g, u_, true);
  prepareSlips(m);
  Emission em{&m, g, &u_, &speed_, opt_.emissionFloor};
  ForwardOut fo;
  runForward(m, em, opt_.slipFloor, fo);
  return fo.logLik;
}

void Engine::fitAll() {
  // the structure fit alternates path and trajectory; repeat it while it still gains, so that
  // a model is compared at its best and not at the first fixed point it reached
  double ll = refitStructure();
  for (int i = 0; i < 4; ++i) {
    const double next = refitStructure();
    if (!(next > ll + 1e-6 * static_cast<double>(obs_.size()))) {
      break;
    }
    ll = next;
  }
  for (int round = 0; round < 2; ++round) {
    for (auto& t : terms_) {
      if (!t->fixed()) {
        t->fit(*this);
      }
    }
    ll = refitStructure();
    for (int i = 0; i < 3; ++i) {
      const double next = refitStructure();
      if (!(next > ll + 1e-6 * static_cast<double>(obs_.size()))) {
        break;
      }
      ll = next;
    }
  }
}

Evaluation Engine::evaluate(bool withNoiseFloor) {
  Impl& m = *impl_;
  Evaluation ev;
  const double ll = logLikelihood();  // refreshes trajectory, debounce, unwrap, slips
  (void)ll;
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
  }
  ev.predicted.resize(m.nSamples);
  ev.pulseIndex.resize(m.nSamples);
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
    ev.pulseIndex[i] = ((m.path[e] % m.P) + m.P) % m.P;
    const double du = u_[e] - u_[e - 1];
    ev.phiRemFrac[i] = du - std::floor(du);
    ev.speedRpm[i] = speed_[e] * 60.0 / m.P;
    ev.revolutions[i] = u_[e] / m.P;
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
