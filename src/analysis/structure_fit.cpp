// The structure fit: the Viterbi path brackets the trajectory, a hinge fit of theta and the offsets
// (the steps in structure_steps.cpp), alternated until the path is stable.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "emission.hpp"
#include "engine_impl.hpp"
#include "structure_steps.hpp"

namespace rwtacho::analysis {

namespace {
constexpr std::array<double, 5> kAnneal{0.2, 0.1, 0.05, 0.02, 0.01};  // pulse spacings
constexpr double kAnnealSlipFraction = 0.005;                         // anneal when more samples than this slipped
constexpr double kPathChangeFraction = 1e-5;                          // structure fit converged: path this stable
}  // namespace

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
  } else if (m.slots.placement == nullptr) {
    std::fill(offsets_.begin(), offsets_.end(), 0.0);
    std::fill(offsetErr_.begin(), offsetErr_.end(), -1.0);
  }
  Geometry g{&offsets_, m.P};
  unwrapCounts(m, obs_, g, u_, m.haveTheta);
  prepareSlips(m);
  if (!m.havePath) {
    // (with gaps from one block on: the raw cumulative count guesses each gap's count)
    const bool gaps = m.nBoundaries > m.nSamples + 1;
    if (!m.hasRef && d.nAffine == 2 && m.nSamples > (gaps ? 1 : 2) * kProgressiveBlock) {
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
  // the edge jitter's rows of the trajectory of the moment: the Viterbi pass and the forward pass
  // at one trajectory differ only in their floor (and at a few boundaries in their window), so the
  // second reads most of its rows from the first (exact, EdgeRowCache; issue 13: 19 % of the
  // jitter case's rows were a row the pass before had computed)
  EdgeRowCache keptRows;
  if (m.haveTheta && m.havePath) {
    // the state we start from counts as a candidate too: a refit never ends worse than it began
    // (its trajectory from the current parameters and terms, not whatever u_ last held)
    computeTrajectory(m, d, u_, speed_);
    acceptEdges(m, g, u_);
    unwrapCounts(m, obs_, g, u_, true);
    Emission em0{&m, g, &u_, &speed_, opt_.emissionFloor};
    keptRows.newTrajectory();
    em0.rows = &keptRows;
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
    // 1. the path brackets the trajectory; 2. the linear parameters fitted to the brackets
    pathBrackets(m, g, lo, hi);
    if (d.nCols > 0) {
      const std::vector<double> prevU = u_;
      effects::BasisContext ctx{m.nBoundaries,         m.tB.data(), prevU.data(), speed_.data(),
                                m.nominalSpeed.data(), m.P,         m.ts};
      for (const auto* basis : m.slots.bases) {
        basis->prepare(ctx);
      }
      const DesignRows rows = evaluateDesign(m, d, ctx);
      hingeFit(m, d, rows, lo, hi, prevU, u_);
      computeSpeed(m, u_, speed_);
    } else {
      computeTrajectory(m, d, u_, speed_);
      m.haveTheta = true;
    }
    // 3. the pulse offsets from the same brackets, and the gauge between them and the phase
    if (m.slots.placement != nullptr) {
      m.slots.placement->fitOffsets(pulseBrackets(m, u_), offsets_, offsetErr_);
      centreOffsets(offsets_, m.uShift, u_);
    }
    for (std::size_t b = 0; b < m.nBoundaries; ++b) {
      bracketResid_[b] = u_[b] - 0.5 * (g.pos(m.path[b]) + g.pos(m.path[b] + 1));
    }
    acceptEdges(m, g, u_);
    unwrapCounts(m, obs_, g, u_, true);
    // 4. the most likely path under the new trajectory. For the structure fit the path must follow
    // the counts, not the model: a boundary the model misplaces is made cheaper (1e-3) than an
    // unexplained slip, so a slightly wrong phase shows up as a violated bracket that the next
    // hinge fit corrects, instead of being explained away by slips that keep the wrong phase.
    Emission em{&m, g, &u_, &speed_, kStructureEmissionFloor};
    keptRows.newTrajectory();  // the trajectory and the pulse offsets have just moved
    em.rows = &keptRows;
    // deterministic annealing on a cold start: the path is first found with boundaries blurred
    // by a few tenths of a spacing, then sharper, so the fit does not lock onto the first
    // consistent-looking path (a hard 0/1 emission has many poor fixed points)
    const bool annealing = coldStart && it < static_cast<int>(kAnneal.size());
    em.annealSigma = annealing ? kAnneal[static_cast<std::size_t>(it)] : 0.0;
    lastPath = m.path;
    runViterbi(m, em, opt_.slipFloor);
    // 5. the likelihood of the new state, the best one kept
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
    const bool same =
        static_cast<double>(pathChanges(lastPath, m.path)) <= kPathChangeFraction * static_cast<double>(m.path.size());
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
    acceptEdges(m, g, u_);
    unwrapCounts(m, obs_, g, u_, true);
  }
  pushCoefficients(m, d);  // hand the fitted coefficients back to their terms
  return lastLl;
}

}  // namespace rwtacho::analysis
