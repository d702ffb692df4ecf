// The analysis engine (include/rwtacho/analysis/engine.hpp): its state, the terms, evaluation.
// Its parts: trajectory.cpp, debounce_filter.cpp, counter_unwrap.cpp, slip_tables.cpp,
// forward_pass.cpp (with emission.hpp), structure_fit.cpp, initial_fits.cpp; engine_impl.hpp.
#include "rwtacho/analysis/engine.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include "emission.hpp"
#include "engine_impl.hpp"
#include "fit_threads.hpp"
#include "forward_thresholds.hpp"
#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/registry.hpp"

namespace rwtacho::analysis {

namespace {
constexpr int kFitAllRefits = 4;       // fitAll(): structure refits while they still gain ...
constexpr int kFitAllRoundRefits = 3;  // ... and after each round of the terms' own fits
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

bool Engine::restartReadsNothing() const {
  const Impl& m = *impl_;
  effects::ModelSlots s;
  rebuildSlots(terms_, s, obs_.hasRef(), obs_.pulsesPerRev);
  if (!s.bases.empty()) {
    return false;
  }
  if (obs_.hasRef()) {
    return true;  // referenceStart(): the reference at the best phase (the scan order aside)
  }
  // progressiveStart() (refitStructure()'s rule): it seeds the whole trajectory
  const bool gaps = m.nBoundaries > m.nSamples + 1;
  return m.nSamples > (gaps ? 1 : 2) * kProgressiveBlock;
}

std::unique_ptr<effects::FitContext> Engine::forkForRestart(const effects::ModelTerm& self,
                                                            effects::ModelTerm*& selfCopy) {
  selfCopy = nullptr;
  if (!besideCanRunElsewhere() || !restartReadsNothing()) {
    return nullptr;
  }
  return forkForEvaluation(self, selfCopy);
}

std::unique_ptr<effects::FitContext> Engine::forkForEvaluation(const effects::ModelTerm& self,
                                                               effects::ModelTerm*& selfCopy) {
  selfCopy = nullptr;
  std::size_t at = terms_.size();
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    at = terms_[i].get() == &self ? i : at;
  }
  if (at == terms_.size() || !besideCanRunElsewhere()) {
    return nullptr;
  }
  auto e = std::make_unique<Engine>(obs_, opt_);
  e->terms_ = cloneTerms();
  e->restoreState(saveState());
  e->converged_ = converged_;
  selfCopy = e->terms_[at].get();
  return e;
}

void Engine::runBeside(const std::function<void()>& here, const std::function<void()>& beside) {
  analysis::runBeside(here, beside);
}

void Engine::adoptStructure(effects::FitContext& fork) {
  auto* e = dynamic_cast<Engine*>(&fork);
  if (e == nullptr || e == this) {
    return;
  }
  restoreState(e->saveState());
  converged_ = e->converged_;
}

// The bound (FitContext::logLikelihoodBoundForAccepted): the forward pass over A_b (runForward) with
// an edge filter's sharp emission, e_b(a) = 1 at a = acceptedBefore[b] (the prediction) and the
// floor f elsewhere, summed over every path (the pass's window and pruning only drop paths). Split
// the mass at boundary b into `on` (at the prediction) and `off` (elsewhere); for a sample with
// logged count c, transition row T(delta) = P(delta | c + delta true), delta = A_b - A_(b-1) - c:
//   on_b  <= Ton on_(b-1) + Tmax off_(b-1)    Ton = max T(n - c) over 0 <= n <= mostAccepted (on to
//                                             on: n = the edges the filter accepted in the sample)
//   off_b <= f S (on_(b-1) + off_(b-1))       S = sum of the row, Tmax its largest entry
// and after a reset (a segment's start) on <= 1, off <= (2W) f (the pass's first row, normalised).
// Every coefficient is >= 0, so the bound of a sum is the sum of the bounds: the log-likelihood is
// at most the sum over samples of the log of on + off, each step normalised (and at least the pass's
// kMinSum, which it gives a sample whose sum is 0).
double Engine::logLikelihoodBoundForAccepted(const MostAcceptedEdges& mostAccepted) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Impl& m = *impl_;
  rebuildSlots(terms_, m.slots, m.hasRef, m.P);
  if (m.slots.edgeFilter == nullptr || m.slots.counter != nullptr) {
    return kInf;  // no filter decides the counts, or the counts are unwrapped against the trajectory
  }
  prepareSlips(m);
  if (m.pulseSlips.active()) {
    return kInf;  // transitions that depend on which pulses pass: not the rows below
  }
  const int H = m.deltaHalf;
  const int tw = 2 * H + 1;
  const bool uniform = m.slots.slips.empty();
  const double slipFloor = opt_.slipFloor;
  const double f = opt_.emissionFloor;
  const double* t0 = uniform ? slipPmf(m, 0, slipFloor) : nullptr;
  std::vector<double> scratch(static_cast<std::size_t>(tw), 0.0);
  const double offAtReset = std::min(1.0, 2.0 * m.stateHalf * f);
  double on = 1.0;
  double off = offAtReset;
  double ll = 0.0;
  std::size_t sample = 0;
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    if (m.isReset[b] != 0) {
      on = 1.0;
      off = offAtReset;
      continue;
    }
    const std::int64_t c = obs_.counts[sample++];
    const double* trans = transitions(m, c, uniform, t0, slipFloor, scratch);
    const std::int64_t most = mostAccepted(m.tB[b - 1], m.tB[b]);
    double tOn = 0.0;
    double tMax = 0.0;
    double sum = 0.0;
    for (int d = -H; d <= H; ++d) {
      const double t = trans[d + H];
      const std::int64_t n = c + d;
      if (n >= 0 && n <= most) {
        tOn = std::max(tOn, t);
      }
      tMax = std::max(tMax, t);
      sum += t;
    }
    const double nextOn = tOn * on + tMax * off;
    const double nextOff = f * sum * (on + off);
    const double s = nextOn + nextOff;
    if (!(s > 0.0)) {
      // the pass gives a sample nothing explains kMinSum (and nothing to the samples after it)
      ll += std::log(kMinSum);
      on = 0.0;
      off = 0.0;
      continue;
    }
    ll += std::log(std::max(s, kMinSum));
    on = nextOn / s;
    off = nextOff / s;
  }
  return ll;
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

void rebuildSlots(const std::vector<std::unique_ptr<effects::ModelTerm>>& terms, effects::ModelSlots& slots,
                  bool hasRef, int pulsesPerRev) {
  slots = effects::ModelSlots{};
  slots.hasReference = hasRef;
  slots.pulsesPerRev = pulsesPerRev;
  for (const auto& t : terms) {
    t->contribute(slots);
  }
}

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
  acceptEdges(m, g, u_);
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
    if (m.slots.counter != nullptr) {
      pred = m.slots.counter->wrap(pred);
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
