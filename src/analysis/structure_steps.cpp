// The steps of the structure fit: brackets from the path, the hinge fit, the offsets' brackets, the gauge.
#include "structure_steps.hpp"

#include <algorithm>
#include <cmath>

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
constexpr double kMidWeight = 1e-6;  // weight of "stay near the bracket centre" in the hinge fit (tiny: it only picks a
                                     // point inside the feasible set)
constexpr double kHuber = 0.05;      // pulse spacings: the hinge fit's robust threshold
constexpr double kMaxTrajectoryError = 1e4;  // pulses between u and the path: a diverged fit
constexpr int kHingeIterations = 60;         // active-set passes of the hinge fit (coarse and fine together)
}  // namespace

std::int64_t pulseOfCount(const Engine::Impl& m, std::int64_t which) {
  const bool deb = m.slots.edgeFilter != nullptr && !m.acceptedBefore.empty();
  if (!deb || which < m.acceptedBase) {
    return which;
  }
  const auto k = static_cast<std::size_t>(which - m.acceptedBase);
  if (k < m.accepted.size()) {
    return m.accepted[k];
  }
  const std::int64_t beyond = static_cast<std::int64_t>(k - m.accepted.size());
  return m.accepted.empty() ? which : m.accepted.back() + 1 + beyond;
}

void pathBrackets(const Engine::Impl& m, const Geometry& g, std::vector<double>& lo, std::vector<double>& hi) {
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    const std::int64_t a = m.path[b];
    lo[b] = g.pos(pulseOfCount(m, a));
    hi[b] = g.pos(pulseOfCount(m, a + 1));
  }
}

DesignRows evaluateDesign(const Engine::Impl& m, const Design& d, const effects::BasisContext& ctx) {
  DesignRows r;
  std::vector<int> idx(static_cast<std::size_t>(std::max(d.maxNnz, 1)));
  std::vector<double> val(idx.size());
  r.rowStart.assign(m.nBoundaries + 1, 0);
  r.rowFixed.assign(m.nBoundaries, 0.0);
  r.colIdx.reserve(m.nBoundaries * static_cast<std::size_t>(std::max(d.maxNnz, 1)));
  r.colVal.reserve(r.colIdx.capacity());
  r.scale.assign(static_cast<std::size_t>(d.nCols), 0.0);
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    const int n = designRow(m, d, ctx, b, idx.data(), val.data(), &r.rowFixed[b]);
    for (int k = 0; k < n; ++k) {
      double& sc = r.scale[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
      sc = std::max(sc, std::fabs(val[static_cast<std::size_t>(k)]));
      r.colIdx.push_back(idx[static_cast<std::size_t>(k)]);
      r.colVal.push_back(val[static_cast<std::size_t>(k)]);
    }
    r.rowStart[b + 1] = r.colIdx.size();
  }
  for (double& s : r.scale) {
    s = s > 0.0 ? s : 1.0;
  }
  r.colScaled.resize(r.colVal.size());
  for (std::size_t at = 0; at < r.colVal.size(); ++at) {
    r.colScaled[at] = r.colVal[at] / r.scale[static_cast<std::size_t>(r.colIdx[at])];
  }
  return r;
}

HingeRow hingeRow(double ub, double lo, double hi, bool finePhase) {
  HingeRow r;
  r.target = 0.5 * (lo + hi);
  const double margin = std::min(finePhase ? kFineMargin : kInsideMargin, 0.25 * (hi - lo));
  if (ub < lo + margin) {
    r.active = 1;
    r.target = lo + margin;
  } else if (ub >= hi - margin) {
    r.active = 1;
    r.target = hi - margin;
  }
  if (r.active != 0) {
    // Huber-weighted: a boundary far outside its bracket is a path error more often than a
    // trajectory error, so it pulls with at most kHuber; the fine phase drops it altogether
    const double excess = std::fabs(ub - r.target);
    if (finePhase) {
      r.weight = excess > kGrossViolation ? 0.0 : 1.0;
    } else {
      r.weight = excess > kHuber ? kHuber / excess : 1.0;
    }
  }
  return r;
}

bool hingeFit(Engine::Impl& m, const Design& d, const DesignRows& rows, const std::vector<double>& lo,
              const std::vector<double>& hi, const std::vector<double>& start, std::vector<double>& u) {
  std::vector<char> active(m.nBoundaries, 2);  // 2: unknown yet
  const bool first = !m.haveTheta;
  // Two phases. Coarse: a margin of kInsideMargin and Huber weights, robust to the path's
  // errors and decisive between many rows just outside and a few far outside. Fine: a hair's
  // margin with the gross rows (path errors, fixed by the next Viterbi pass) left out, so
  // every row that can be inside ends inside: a bracket is a yes/no constraint.
  bool finePhase = false;
  std::vector<double> coarseScaled;
  for (int inner = 0; inner < kHingeIterations; ++inner) {
    numeric::NormalEquations ne(d.nCols);
    bool changed = false;
    for (std::size_t b = 0; b < m.nBoundaries; ++b) {
      const int n = static_cast<int>(rows.rowStart[b + 1] - rows.rowStart[b]);
      const int* rowIdx = rows.colIdx.data() + rows.rowStart[b];
      const double* rowVal = rows.colScaled.data() + rows.rowStart[b];
      const double mid = 0.5 * (lo[b] + hi[b]);
      const double y0 = m.refBase[b] + rows.rowFixed[b] + m.uShift;
      if (first && inner == 0) {
        ne.addSparse(rowIdx, rowVal, n, 1.0, mid - y0);  // no trajectory yet: the centres
        continue;
      }
      const HingeRow h = hingeRow(u[b], lo[b], hi[b], finePhase);
      changed = changed || (h.active != active[b]);
      active[b] = h.active;
      // the hinge where violated, and a weak pull to the centre everywhere
      if (h.active != 0 && h.weight > 0.0) {
        ne.addSparse(rowIdx, rowVal, n, h.weight, h.target - y0);
      }
      ne.addSparse(rowIdx, rowVal, n, finePhase ? kMidWeightFine : kMidWeight, mid - y0);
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
      m.theta[static_cast<std::size_t>(k)] = sol[static_cast<std::size_t>(k)] / rows.scale[static_cast<std::size_t>(k)];
    }
    // u from theta (bases evaluated on the same previous trajectory as the design)
    for (std::size_t b = 0; b < m.nBoundaries; ++b) {
      double x = m.refBase[b] + rows.rowFixed[b] + m.uShift;
      for (std::size_t at = rows.rowStart[b]; at < rows.rowStart[b + 1]; ++at) {
        x += rows.colVal[at] * m.theta[static_cast<std::size_t>(rows.colIdx[at])];
      }
      u[b] = x;
    }
    m.haveTheta = true;
    double worst = 0.0;
    for (std::size_t b = 0; b < m.nBoundaries; ++b) {
      worst = std::max(worst, std::fabs(u[b] - static_cast<double>(m.path[b])));
    }
    if (!(worst < kMaxTrajectoryError)) {
      u = start;  // diverged (e.g. a degenerate basis): keep the previous trajectory
      return false;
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
            m.theta[static_cast<std::size_t>(k)] * rows.scale[static_cast<std::size_t>(k)];
      }
    }
  }
  return true;
}

effects::OffsetBrackets pulseBrackets(const Engine::Impl& m, const std::vector<double>& u) {
  // d_k <= u_b - a for the pulse passed, d_k > u_b - a - 1 for the next one. With an edge filter
  // the path counts accepted edges: the accepted pulse and the next accepted one (the pulses the
  // filter dropped between them say nothing of the boundary)
  effects::OffsetBrackets br;
  br.up.resize(static_cast<std::size_t>(m.P));
  br.dn.resize(static_cast<std::size_t>(m.P));
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    const std::int64_t a = pulseOfCount(m, m.path[b]);
    const std::int64_t a1 = pulseOfCount(m, m.path[b] + 1);
    const auto k0 = static_cast<std::size_t>(((a % m.P) + m.P) % m.P);
    const auto k1 = static_cast<std::size_t>(((a1 % m.P) + m.P) % m.P);
    br.up[k0].push_back(u[b] - static_cast<double>(a));
    br.dn[k1].push_back(u[b] - static_cast<double>(a1));
  }
  return br;
}

void centreOffsets(std::vector<double>& offsets, double& uShift, std::vector<double>& u) {
  double mean = 0.0;
  for (double v : offsets) {
    mean += v;
  }
  mean /= static_cast<double>(offsets.size());
  for (double& v : offsets) {
    v -= mean;
  }
  uShift -= mean;
  for (double& v : u) {
    v -= mean;
  }
}

std::size_t pathChanges(const std::vector<std::int64_t>& before, const std::vector<std::int64_t>& after) {
  if (before.size() != after.size()) {
    return after.size();
  }
  std::size_t changes = 0;
  for (std::size_t b = 0; b < after.size(); ++b) {
    changes += before[b] != after[b] ? 1U : 0U;
  }
  return changes;
}

}  // namespace rwtacho::analysis
