// The likelihood: the forward algorithm and Viterbi over the true pulse index A_b.
#include <algorithm>
#include <cmath>

#include "emission.hpp"
#include "engine_impl.hpp"
#include "forward_thresholds.hpp"
#include "pulse_forward.hpp"
#include "viterbi_backtrack.hpp"

namespace rwtacho::analysis {

namespace {
// runForward()'s early stop of a pass that cannot win: a margin (relative to the target) far above
// the rounding of the sums, so the bound never stops a pass that would have won
constexpr double kAbandonMargin = 1e-9;
}  // namespace

namespace {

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
double logTransitionBound(Engine::Impl& m, std::size_t B, bool uniform, const double* t0, double slipFloor,
                          std::vector<double>& scratch) {
  const int tw = 2 * m.deltaHalf + 1;
  thread_local std::vector<char> seen;  // kept by the thread: no allocation per pass (issue 13)
  seen.clear();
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
void runForward(Engine::Impl& m, const Emission& em, double slipFloor, ForwardOut& out) {
  if (m.pulseSlips.active()) {
    runForwardByPulse(m, em, slipFloor, out);  // slips by pulse or history: pulse_forward.cpp
    return;
  }
  const std::size_t B = m.nBoundaries;
  const int H = m.deltaHalf;  // slips -H..H
  const int W = m.stateHalf;  // states lo..lo+2W
  const int win = 2 * W + 1;
  const int tw = 2 * H + 1;
  // the pass's buffers, kept by the thread (issue 13: the ranking's passes on 16 to 64 samples, most
  // stopped after a few, allocated seven each); each is set as it was allocated before
  thread_local std::vector<double> prev, cur, e, scratch, rest;
  thread_local std::vector<int> active;
  prev.assign(static_cast<std::size_t>(win), 0.0);
  cur.assign(static_cast<std::size_t>(win), 0.0);
  e.assign(static_cast<std::size_t>(win), 0.0);
  active.assign(static_cast<std::size_t>(win), 0);
  scratch.assign(static_cast<std::size_t>(tw), 0.0);
  rest.clear();
  std::int64_t prevLo = 0;
  out.logLik = 0.0;
  std::size_t sample = 0;
  const bool uniform = m.slots.slips.empty();
  const double* t0 = uniform ? slipPmf(m, 0, slipFloor) : nullptr;
  const bool mayAbandon = out.abandonBelow > kNegInf && out.nll == nullptr && out.entropy == nullptr;
  // what the samples after boundary b can add at most: per sample the log of the largest
  // transition row sum plus the log of the largest emission probability (a spread boundary cannot
  // put more than one bin's mass on one pulse index)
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
    // cur[i] = e[i] * sum_j prev[j] trans[shift + i - j]: the previous states in the outer loop,
    // each over the states its slips reach (the same sums in the same order as state by state)
    double sum = 0.0;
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
    if (out.entropy != nullptr) {
      // the predictive distribution of the logged count, p(c') for c' near c, and its entropy: c'
      // in [c - R, c + R], R the slips' reach H, or kEntropySpreadSd standard deviations of a
      // spread boundary when that is wider (a jitter of several pulse spacings spreads the count
      // over more than the slips reach; see entropyReach())
      const int R = entropyReach(em, b, H);
      const auto nc = static_cast<std::size_t>(2 * R + 1);
      double total = 0.0;
      std::vector<double> pc(nc, 0.0);
      std::vector<double> ec(R == H ? static_cast<std::size_t>(3 * tw) : static_cast<std::size_t>(win + 2 * R + 2 * H),
                             0.0);
      const std::int64_t eLo = prevLo + c - R - H;
      em.row(b, eLo, static_cast<int>(ec.size()), ec.data());
      // The same sum, factored: with slips that depend on the count alone the weight of a true
      // count mTrue, q(mTrue) = sum_j prev[j] ec[j + mTrue - c + R + H], is shared by every logged
      // count c' = mTrue - delta, so p(c') = sum_mTrue q(mTrue) pmf_mTrue(mTrue - c') costs
      // (2R + 2H + 1) (win + 2H + 1) products instead of (2H + 1)(2R + 1) win (the same terms;
      // only the order of the roundings differs)
      std::vector<double> q(static_cast<std::size_t>(2 * R + 2 * H + 1), 0.0);  // mTrue = c - R - H + i
      for (int j = 0; j < win; ++j) {
        const double pj = prev[static_cast<std::size_t>(j)];
        if (pj <= kEntropyPrune) {
          continue;
        }
        for (int i = 0; i <= 2 * R + 2 * H; ++i) {
          q[static_cast<std::size_t>(i)] += pj * ec[static_cast<std::size_t>(j + i)];
        }
      }
      for (int i = 0; i <= 2 * R + 2 * H; ++i) {
        const std::int64_t mTrue = c - R - H + i;
        const double qi = q[static_cast<std::size_t>(i)];
        if (mTrue < 0 || qi == 0.0) {
          continue;
        }
        const double* t = uniform ? t0 : slipPmf(m, mTrue, slipFloor);
        // c' = mTrue - dd in [c - R, c + R]: dd in [mTrue - c - R, mTrue - c + R] within [-H, H]
        const int ddLo = std::max(-H, static_cast<int>(mTrue - c) - R);
        const int ddHi = std::min(H, static_cast<int>(mTrue - c) + R);
        for (int dd = ddLo; dd <= ddHi; ++dd) {
          const std::int64_t cc = mTrue - dd;
          if (cc < 0) {
            continue;
          }
          pc[static_cast<std::size_t>(cc - c + R)] += qi * t[dd + H];
        }
      }
      for (double p : pc) {
        total += p;
      }
      double h = 0.0;
      for (double p : pc) {
        if (p > 0.0 && total > 0.0) {
          const double share = p / total;
          h -= share * std::log(share);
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
void runViterbi(Engine::Impl& m, const Emission& em, double slipFloor) {
  if (m.pulseSlips.active()) {
    runViterbiByPulse(m, em, slipFloor);  // slips by pulse or history: pulse_forward.cpp
    return;
  }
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
  auto finishSegment = [&](std::size_t endB) { backtrackSegment(m, win, segStart, endB, argmaxOf(prev)); };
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

}  // namespace rwtacho::analysis
