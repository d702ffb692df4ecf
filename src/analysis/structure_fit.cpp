// The structure fit: the Viterbi path brackets the trajectory, a hinge fit of theta and the offsets.
#include <algorithm>
#include <cmath>
#include <vector>

#include "emission.hpp"
#include "engine_impl.hpp"
#include "rwtacho/numeric/linalg.hpp"

namespace rwtacho::analysis {

namespace {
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
constexpr double kHuber = 0.05;      // pulse spacings: the hinge fit's robust threshold
constexpr double kMaxTrajectoryError = 1e4;  // pulses between u and the path: a diverged fit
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
  } else if (!m.slots.fitOffsets) {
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

}  // namespace rwtacho::analysis
