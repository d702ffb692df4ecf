// The forward pass and Viterbi with slip channels by pulse or by the sample's history. The same
// sums as the dense steps, in the same order, so the same results to the last bit
// (tests/analysis/engine/test_pulse_forward.cpp), but each step works only where there is weight:
// - a channel of scope Sample may move one sample by its whole count (a latch that freezes), so
//   the window holds as many states as the tables have slips (prepareSlips()); yet its rows are
//   sparse (no slip, the floor's few, the sample's count), so a step visits the active previous
//   states times their rows' non-zero slips, not the window;
// - the states a step reaches (PulseSlips::Range) are the only ones whose emission is computed,
//   and the next step's argmax, active states and normalisation run over that range alone (the
//   window's other states are exactly 0);
// - the noise floor's predictive sum visits each row's non-zero slips.
// A sample's cost thus follows the states with weight, not the count per sample.
#include "pulse_forward.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "emission.hpp"
#include "forward_thresholds.hpp"
#include "viterbi_backtrack.hpp"

namespace rwtacho::analysis {

namespace {

using Range = PulseSlips::Range;

/// The first state of the largest weight (0 when every weight is 0), as forward_pass.cpp's
/// argmaxOf over the whole window: outside r every weight is 0.
int argmaxIn(const std::vector<double>& v, Range r) {
  int best = 0;
  for (int i = r.first; i <= r.last; ++i) {
    if (v[static_cast<std::size_t>(i)] > v[static_cast<std::size_t>(best)]) {
      best = i;
    }
  }
  return best;
}

void zero(std::vector<double>& v, Range r) {
  if (r.first <= r.last) {
    std::fill(v.begin() + r.first, v.begin() + r.last + 1, 0.0);
  }
}

/// The states of r above the threshold, in order.
int activeIn(const std::vector<double>& v, Range r, double above, std::vector<int>& active) {
  int n = 0;
  for (int j = r.first; j <= r.last; ++j) {
    if (v[static_cast<std::size_t>(j)] > above) {
      active[static_cast<std::size_t>(n++)] = j;
    }
  }
  return n;
}

/// The noise floor's terms of one logged count c and history class when every state reads the
/// same row for a true count (PulseSlips::sharedRowClass()): each true count's non-zero slips that
/// give a logged count within [c - R, c + R], in the order predictiveEntropy() takes them (true
/// count, then slip). Valid for one forward pass (its tables and floor).
/// The terms are kept by logged count (cell), each cell's in their order: a cell's sum then adds
/// the same terms in the same order as the loop over states then terms (state j, then term q), in
/// a register instead of through P(c')'s memory. What lists them (listEntropyTaps()) keeps its
/// scratch to itself; js and pjs are a sample's, kept here only so that each sample does not
/// allocate them again.
struct EntropyTaps {
  std::int64_t c = -1;
  int reach = -1;
  int cls = -1;
  std::vector<int> cellStart;  // cell a's terms are cellOff[cellStart[a] .. cellStart[a + 1])
  std::vector<int> cellOff;    // mTrue - (c - R - H), the emission's index less the state j, by cell
  std::vector<double> cellP;   // the slip's probability, likewise
  std::vector<int> js;         // a sample's states above kEntropyPrune (scratch)
  std::vector<double> pjs;     // and their weights
};

/// Lists the terms of logged count c, reach R and class cls into taps (the rows of the true counts
/// c - R - H..c + R + H, read once each; their slips that give a logged count within [c - R, c + R]).
void listEntropyTaps(Engine::Impl& m, const SlipStepSample& here, std::int64_t firstPulse, std::int64_t c, int R,
                     int cls, double slipFloor, EntropyTaps& taps) {
  const int H = m.deltaHalf;
  taps.c = c;
  taps.reach = R;
  taps.cls = cls;
  struct Term {
    int off;  // mTrue - (c - R - H)
    int at;   // the logged count's index cc - (c - R)
    double p;
  };
  std::vector<Term> terms;
  for (std::int64_t mTrue = std::max<std::int64_t>(0, c - R - H); mTrue <= c + R + H; ++mTrue) {
    const PulseSlips::Row& row = m.pulseSlips.pmfRow(here, firstPulse, mTrue, slipFloor);
    for (std::size_t u = 0; u < row.nz.size(); ++u) {
      const std::int64_t cc = mTrue - (row.nz[u] - H);
      if (cc < 0 || cc < c - R || cc > c + R) {
        continue;
      }
      terms.push_back(Term{static_cast<int>(mTrue - (c - R - H)), static_cast<int>(cc - (c - R)), row.v[u]});
    }
  }
  // by cell, each cell's terms in their order (a stable counting sort)
  const int cells = 2 * R + 1;
  taps.cellStart.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (const Term& t : terms) {
    ++taps.cellStart[static_cast<std::size_t>(t.at) + 1];
  }
  for (int a = 0; a < cells; ++a) {
    taps.cellStart[static_cast<std::size_t>(a) + 1] += taps.cellStart[static_cast<std::size_t>(a)];
  }
  taps.cellOff.resize(terms.size());
  taps.cellP.resize(terms.size());
  std::vector<int> fill(taps.cellStart.begin(), taps.cellStart.end() - 1);
  for (const Term& t : terms) {
    const auto to = static_cast<std::size_t>(fill[static_cast<std::size_t>(t.at)]++);
    taps.cellOff[to] = t.off;
    taps.cellP[to] = t.p;
  }
}

/// The predictive entropy of the logged count near c (forward_pass.cpp's sum over c' = c-R..c+R,
/// R = entropyReach(): the slips' reach H or 10 sd of a spread boundary, previous states j and
/// slips dd of P(c') = sum prev[j] pmf(c' + dd)[dd] ec[...]): here over the rows' non-zero slips,
/// scattered into P(c'). For each c' the terms arrive in the order of j, then of the true count
/// c' + dd, that is of dd: the dense sum's order, less its zero terms.
double predictiveEntropy(Engine::Impl& m, const Emission& em, std::size_t b, const SlipStepSample& here,
                         const std::vector<double>& prev, Range pr, std::int64_t prevLo, std::int64_t c,
                         double slipFloor, std::vector<double>& ec, std::vector<double>& pc, EntropyTaps& taps) {
  const int H = m.deltaHalf;
  const int tw = 2 * H + 1;
  const int R = entropyReach(em, b, H);
  // the true pulse indices prevLo + j + mTrue, j in the window, mTrue in [c - R - H, c + R + H]
  const int ne = R == H ? 3 * tw : static_cast<int>(prev.size()) + 2 * R + 2 * H;
  ec.resize(static_cast<std::size_t>(ne));
  pc.assign(static_cast<std::size_t>(2 * R + 1), 0.0);
  const std::int64_t eLo = prevLo + c - R - H;
  em.row(b, eLo, ne, ec.data());
  const int cls = m.pulseSlips.sharedRowClass(here);
  if (cls >= 0) {
    // every state reads the same rows: the terms of the loop below, less the row lookups and the
    // slips that miss [c - R, c + R], listed once per logged count and class (the same products
    // added in the same order, so the same sums to the last bit)
    if (taps.c != c || taps.reach != R || taps.cls != cls) {
      listEntropyTaps(m, here, prevLo + pr.first + 1, c, R, cls, slipFloor, taps);
    }
    taps.js.clear();
    taps.pjs.clear();
    for (int j = pr.first; j <= pr.last; ++j) {
      const double pj = prev[static_cast<std::size_t>(j)];
      if (pj > kEntropyPrune) {
        taps.js.push_back(j);
        taps.pjs.push_back(pj);
      }
    }
    const std::size_t ns = taps.js.size();
    const int cells = 2 * R + 1;
    for (int a = 0; a < cells; ++a) {
      const int t0 = taps.cellStart[static_cast<std::size_t>(a)];
      const int t1 = taps.cellStart[static_cast<std::size_t>(a) + 1];
      double acc = 0.0;  // pc[a], 0 before
      for (std::size_t u = 0; u < ns; ++u) {
        const int j = taps.js[u];
        const double pj = taps.pjs[u];
        for (int t = t0; t < t1; ++t) {
          const int k = j + taps.cellOff[static_cast<std::size_t>(t)];  // prevLo + j + mTrue - eLo
          if (k >= ne) {
            continue;
          }
          acc += pj * taps.cellP[static_cast<std::size_t>(t)] * ec[static_cast<std::size_t>(k)];
        }
      }
      pc[static_cast<std::size_t>(a)] = acc;
    }
  }
  for (int j = pr.first; j <= pr.last && cls < 0; ++j) {
    const double pj = prev[static_cast<std::size_t>(j)];
    if (pj <= kEntropyPrune) {
      continue;
    }
    for (std::int64_t mTrue = std::max<std::int64_t>(0, c - R - H); mTrue <= c + R + H; ++mTrue) {
      const std::int64_t k = prevLo + j + mTrue - eLo;
      if (k < 0 || k >= ne) {
        continue;
      }
      const double ek = ec[static_cast<std::size_t>(k)];
      const PulseSlips::Row& row = m.pulseSlips.pmfRow(here, prevLo + j + 1, mTrue, slipFloor);
      for (std::size_t u = 0; u < row.nz.size(); ++u) {
        const std::int64_t cc = mTrue - (row.nz[u] - H);  // the logged count of slip dd = nz - H
        if (cc < 0 || cc < c - R || cc > c + R) {
          continue;
        }
        pc[static_cast<std::size_t>(cc - c + R)] += pj * row.v[u] * ek;
      }
    }
  }
  double total = 0.0;
  for (double p : pc) {
    total += p;
  }
  double h = 0.0;
  for (double p : pc) {
    if (p > 0.0 && total > 0.0) {
      const double q = p / total;
      h -= q * std::log(q);
    }
  }
  return h;
}

/// A step's window for logged count c after the window at prevLo, whose state `best` carries the
/// most weight: the true pulse count lo of its state 0 (best's, plus c and the expected slip, less
/// W) and the shift of a slip, delta = shift + i - j from previous state j to state i.
struct StepWindow {
  std::int64_t lo = 0;
  std::int64_t shift = 0;
};
StepWindow stepWindow(Engine::Impl& m, std::int64_t prevLo, int best, std::int64_t c, double slipFloor) {
  const double ed = expectedDelta(m, c, slipFloor);
  const std::int64_t lo = prevLo + best + c + static_cast<std::int64_t>(std::llround(ed)) - m.stateHalf;
  return StepWindow{lo, lo - prevLo - c};
}

/// cur[i] *= e[i] over r, and the sum of the results in their order (the step's probability). A
/// function of its own, not inlined, so that the sum is a register of this loop: in the step's long
/// body it was a stack slot (inlined, too), and each addition waited for the one before it through
/// memory.
[[gnu::noinline]] double weigh(double* cur, const double* e, Range r) {
  double sum = 0.0;
  for (int i = r.first; i <= r.last; ++i) {
    cur[i] *= e[i];
    sum += cur[i];
  }
  return sum;
}

/// cur[i] *= e[i] over r, and the largest result (Viterbi's), as weigh().
[[gnu::noinline]] double weighMax(double* cur, const double* e, Range r) {
  double mx = 0.0;
  for (int i = r.first; i <= r.last; ++i) {
    cur[i] *= e[i];
    mx = std::max(mx, cur[i]);
  }
  return mx;
}

/// Normalises cur over r (cur[i] *= inv) and finds, in the same loop, what the next step's
/// argmaxIn() and activeIn() would find on the result: the same values in the same order, so the
/// same first state of the largest weight and the same active states.
struct Normalised {
  int best = 0;
  int nActive = 0;
};
Normalised normalise(std::vector<double>& cur, Range r, double inv, double above, std::vector<int>& active) {
  Normalised out;
  double bv = cur[0];  // argmaxIn() starts at state 0 (0 outside r, or its normalised value below)
  for (int i = r.first; i <= r.last; ++i) {
    const double x = cur[static_cast<std::size_t>(i)] * inv;
    cur[static_cast<std::size_t>(i)] = x;
    if (i == 0) {
      bv = x;
    } else if (x > bv) {
      out.best = i;
      bv = x;
    }
    if (x > above) {
      active[static_cast<std::size_t>(out.nActive++)] = i;
    }
  }
  return out;
}

/// The early stop of a pass that cannot win (ForwardOut::abandonBelow), as forward_pass.cpp's: a
/// margin (relative to the target) far above the rounding of the sums, so the bound never stops a
/// pass that would have won.
constexpr double kAbandonMargin = 1e-9;

/// What the samples after boundary b can add at most to the pass's log-likelihood, rest[b] (rest[B]
/// = 0): per sample the log of the largest transition row sum its step may read
/// (PulseSlips::transitionSumBound(); the previous states sum to 1) plus that of the largest
/// emission probability (a spread boundary puts at most one bin's mass on a pulse index), and at
/// least log(kMinSum), the pass's value of a sample nothing explains. False (no bound) when a
/// sample's rows are not cached.
bool restBounds(Engine::Impl& m, const Emission& em, double slipFloor, std::vector<double>& rest) {
  const std::size_t B = m.nBoundaries;
  double widest = 0.0;
  for (int k = 0; k < m.P; ++k) {
    widest = std::max(widest, em.g.pos(k + 1) - em.g.pos(k));
  }
  std::vector<double> add(B, 0.0);
  std::size_t sample = 0;
  for (std::size_t b = 0; b < B; ++b) {
    if (m.isReset[b] != 0) {
      continue;
    }
    const SlipStepSample here{sample, m.tB[b], m.countsEff.data()};
    const double rowSum = m.pulseSlips.transitionSumBound(here, m.countsEff[sample], slipFloor);
    if (!(rowSum < std::numeric_limits<double>::infinity())) {
      return false;
    }
    add[b] = std::max(std::log(rowSum) + std::log(em.maxProbability(b, widest)), std::log(kMinSum));
    ++sample;
  }
  rest.assign(B + 1, 0.0);
  for (std::size_t b = B; b-- > 0;) {
    rest[b] = rest[b + 1] + add[b];
  }
  return true;
}

}  // namespace

void runForwardByPulse(Engine::Impl& m, const Emission& em, double slipFloor, ForwardOut& out) {
  const std::size_t B = m.nBoundaries;
  const int W = m.stateHalf;
  const int win = 2 * W + 1;
  std::vector<double> prev(static_cast<std::size_t>(win), 0.0);
  std::vector<double> cur(static_cast<std::size_t>(win), 0.0);
  std::vector<double> e(static_cast<std::size_t>(win), 0.0);
  std::vector<int> active(static_cast<std::size_t>(win), 0);
  std::vector<int> activeNext(static_cast<std::size_t>(win), 0);
  Normalised next;             // prev's argmax and active states (in activeNext), found as it was normalised
  bool known = false;          // next holds them (false after a reset)
  std::vector<double> ec, pc;  // predictiveEntropy()'s emission row and P(c'), sized there
  EntropyTaps taps;            // and its terms of the last logged count
  Range pr;                    // where prev may be non-zero
  Range cr;                    // where cur may be non-zero (what it held two steps ago)
  std::int64_t prevLo = 0;
  out.logLik = 0.0;
  std::size_t sample = 0;
  // a scan's pass that cannot end above abandonBelow stops (logLik -inf), as forward_pass.cpp's:
  // exact, the samples left add at most rest[b + 1]
  std::vector<double> rest;
  const bool mayAbandon =
      out.abandonBelow > kNegInf && out.nll == nullptr && out.entropy == nullptr && restBounds(m, em, slipFloor, rest);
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
      cr = pr;
      pr = Range{0, win - 1};
      known = false;
      continue;
    }
    const std::int64_t c = m.countsEff[sample];
    const int best = known ? next.best : argmaxIn(prev, pr);
    const auto [lo, shift] = stepWindow(m, prevLo, best, c, slipFloor);
    if (known) {
      active.swap(activeNext);
    } else {
      m.pulseSlips.countScan();  // argmaxIn() and activeIn()
      m.pulseSlips.countScan();
    }
    const int nActive = known ? next.nActive : activeIn(prev, pr, kPrune, active);
    const SlipStepSample here{sample, m.tB[b], m.countsEff.data()};
    zero(cur, cr);
    const Range r = m.pulseSlips.forwardSums(here, prev.data(), active.data(), nActive, prevLo, shift, c, win,
                                             cur.data(), slipFloor);
    double sum = 0.0;
    if (r.first <= r.last) {
      em.row(b, lo + r.first, r.last - r.first + 1, e.data() + r.first);
      sum = weigh(cur.data(), e.data(), r);
    }
    if (out.entropy != nullptr) {
      (*out.entropy)[sample] = predictiveEntropy(m, em, b, here, prev, pr, prevLo, c, slipFloor, ec, pc, taps);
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
    next = normalise(cur, r, 1.0 / sum, kPrune, activeNext);
    m.pulseSlips.countScan();
    known = true;
    prevLo = lo;
    prev.swap(cur);
    cr = pr;
    pr = r;
    ++sample;
  }
}

void runViterbiByPulse(Engine::Impl& m, const Emission& em, double slipFloor) {
  const std::size_t B = m.nBoundaries;
  const int W = m.stateHalf;
  const int win = 2 * W + 1;
  m.winLo.assign(B, 0);
  m.maxWin = win;
  m.path.assign(B, 0);
  // the back pointers only over the states each step reached (SparseBack, viterbi_backtrack.hpp):
  // a dense row per boundary would cost 2W + 1 entries per sample, 2.9 GB at a million samples
  // of 6000 rpm with a latch; m.back holds the rows' entries one after the other
  m.back.clear();
  m.back.shrink_to_fit();
  SparseBack sb;
  sb.rows.assign(B, SparseBack::RowAt{});
  std::vector<std::uint16_t> back(static_cast<std::size_t>(win), SparseBack::kUnset);
  std::vector<double> prev(static_cast<std::size_t>(win), 0.0);
  std::vector<double> cur(static_cast<std::size_t>(win), 0.0);
  std::vector<double> e(static_cast<std::size_t>(win), 0.0);
  std::vector<int> active(static_cast<std::size_t>(win), 0);
  std::vector<int> activeNext(static_cast<std::size_t>(win), 0);
  Normalised next;  // as in runForwardByPulse()
  bool known = false;
  Range pr;
  Range cr;
  std::int64_t prevLo = 0;
  std::size_t sample = 0;
  std::size_t segStart = 0;
  auto finishSegment = [&](std::size_t endB) { backtrackSparse(m, sb, segStart, endB, argmaxIn(prev, pr)); };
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
      cr = pr;
      pr = Range{0, win - 1};
      known = false;
      continue;
    }
    const std::int64_t c = m.countsEff[sample];
    const int best = known ? next.best : argmaxIn(prev, pr);
    const auto [lo, shift] = stepWindow(m, prevLo, best, c, slipFloor);
    if (known) {
      active.swap(activeNext);
    }
    const int nActive = known ? next.nActive : activeIn(prev, pr, kPruneViterbi, active);
    zero(cur, cr);
    const Range r =
        m.pulseSlips.viterbiMaxima(SlipStepSample{sample, m.tB[b], m.countsEff.data()}, prev.data(), active.data(),
                                   nActive, prevLo, shift, c, win, cur.data(), back.data(), slipFloor);
    // the states no previous state reaches point to the best one (as a row filled with it first)
    sb.keep(b, r.first, r.last, static_cast<std::uint16_t>(best), back.data(), m.back);
    double mx = 0.0;
    if (r.first <= r.last) {
      em.row(b, lo + r.first, r.last - r.first + 1, e.data() + r.first);
      mx = weighMax(cur.data(), e.data(), r);
    }
    m.winLo[b] = lo;
    Range reached = r;
    if (mx > 0.0) {
      next = normalise(cur, r, 1.0 / mx, kPruneViterbi, activeNext);
      known = true;
    } else {
      std::fill(cur.begin(), cur.end(), 1.0);  // nothing reachable: restart uniformly
      reached = Range{0, win - 1};
      known = false;
    }
    prevLo = lo;
    prev.swap(cur);
    cr = pr;
    pr = reached;
    ++sample;
  }
  if (B > 0) {
    finishSegment(B - 1);
  }
  m.havePath = true;
}

}  // namespace rwtacho::analysis
