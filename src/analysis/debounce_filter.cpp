// Debounce: which pulses the input filter accepts along the current trajectory.
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine_impl.hpp"

namespace rwtacho::analysis {

namespace {
constexpr double kMaxPulsesPerSampleWalk = 1e6;  // a trajectory this fast is broken: do not walk it
constexpr double kDebounceFastMargin = 1e-9;     // computeDebounce()'s exact fast path: relative margin
constexpr double kDebounceFastMarginSec = 1e-9;  // ... and absolute (rounding of times up to 1e6 s)
// A gap (lost samples) of at most this many pulse spacings is walked pulse by pulse like a sample;
// a longer one resumes as if every pulse in it passed. A bound on the walk's cost (a gap of hours
// at 3600 pulses/s), and far beyond what the filter's state can be followed over: which pulses a
// dead time longer than the spacing keeps (odd or even ones) flips with any trajectory error of
// one spacing, which a fitted trajectory accumulates long before 1e5 spacings.
constexpr double kMaxGapPulsesWalked = 1e5;
}  // namespace

void computeDebounce(Engine::Impl& m, const Geometry& g, const std::vector<double>& u) {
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
      // a trajectory this far off in one sample (or not finite across a gap) is a failed fit: no
      // debounce model on it
      const double walkLimit = m.isReset[b] != 0 ? std::numeric_limits<double>::infinity() : kMaxPulsesPerSampleWalk;
      if (!(std::fabs(u1 - u0) < walkLimit)) {
        m.acceptedBefore.clear();
        m.accepted.clear();
        return;
      }
      // A gap (lost samples) is walked like a sample: the logging lost samples, the filter kept
      // running on the wheel's continuous trajectory, so which pulses it accepts after the gap
      // carries across. A gap too long to walk resumes as if every pulse in it passed.
      if (m.isReset[b] != 0 && !(u1 - u0 <= kMaxGapPulsesWalked)) {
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

}  // namespace rwtacho::analysis
