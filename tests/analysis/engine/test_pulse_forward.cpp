// The forward pass and Viterbi with a slip channel of scope Sample (src/analysis/pulse_forward.cpp),
// on logs of the freezing latch at 300 and 1000 rpm: the likelihood, each sample's error and
// predictive entropy, and the most likely path equal those of the dense algorithm (every state of
// the window against every slip of the table, written out below as the reference) to the last
// bit, while the work per sample does not grow with the count.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <gtest/gtest.h>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "emission.hpp"
#include "engine_fixture.hpp"
#include "rwtacho/analysis/engine.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

constexpr double kFloor = 1e-6;

int argmaxOf(const std::vector<double>& v) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(v.size()); ++i) {
    if (v[static_cast<std::size_t>(i)] > v[static_cast<std::size_t>(best)]) {
      best = i;
    }
  }
  return best;
}

/// The dense reference: the window of 2W+1 states around the most likely previous state advanced
/// by the logged count, every previous state above 1e-13 against every slip -H..H of its table,
/// the emission of every state; the predictive distribution of the logged count over c-H..c+H.
struct DenseOut {
  double logLik = 0.0;
  std::vector<double> nll, entropy;
  std::vector<std::int64_t> path;
};

/// The predictive entropy of boundary b's logged count by brute force: P(c') for every count
/// c' = 0..c + kAll, over every previous state with weight, every slip of its table and the true
/// pulse index it gives (the emission of each), normalised; no range about the logged count.
/// kAll reaches 2H + 40 sd of the boundary's spread past c: beyond, every term is the floor's.
double bruteForceEntropy(an::Engine::Impl& m, const an::Emission& em, std::size_t b, const an::SlipStepSample& here,
                         const std::vector<double>& prev, std::int64_t prevLo, std::int64_t c) {
  const int H = m.deltaHalf;
  const auto all = static_cast<std::int64_t>(2 * H + std::ceil(40.0 * em.spread(b)));
  const std::int64_t cMax = c + all;
  const std::int64_t aLo = prevLo;  // the true pulse index prevLo + j + mTrue, mTrue >= 0
  const std::int64_t aHi = prevLo + static_cast<std::int64_t>(prev.size()) + cMax + H;
  std::vector<double> e(static_cast<std::size_t>(aHi - aLo + 1));
  em.row(b, aLo, static_cast<int>(e.size()), e.data());
  std::vector<double> pc(static_cast<std::size_t>(cMax + 1), 0.0);
  for (std::size_t j = 0; j < prev.size(); ++j) {
    if (!(prev[j] > 0.0)) {
      continue;
    }
    for (std::int64_t mTrue = 0; mTrue <= cMax + H; ++mTrue) {
      const double* t = m.pulseSlips.pmf(here, prevLo + static_cast<std::int64_t>(j) + 1, mTrue, kFloor);
      const double ej = e[static_cast<std::size_t>(static_cast<std::int64_t>(j) + mTrue)];
      for (int dd = -H; dd <= H; ++dd) {
        const std::int64_t cc = mTrue - dd;
        if (cc >= 0 && cc <= cMax) {
          pc[static_cast<std::size_t>(cc)] += prev[j] * t[dd + H] * ej;
        }
      }
    }
  }
  double total = 0.0;
  for (double p : pc) {
    total += p;
  }
  double h = 0.0;
  for (double p : pc) {
    if (p > 0.0) {
      h -= p / total * std::log(p / total);
    }
  }
  return h;
}

/// With `brute`, each sample's predictive entropy by bruteForceEntropy() as well.
DenseOut denseForward(an::Engine::Impl& m, const an::Emission& em, std::vector<double>* brute = nullptr) {
  DenseOut out;
  const int H = m.deltaHalf;
  const int W = m.stateHalf;
  const int win = 2 * W + 1;
  const int tw = 2 * H + 1;
  std::vector<double> prev(win), cur(win), e(win);
  std::int64_t prevLo = 0;
  std::size_t sample = 0;
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    if (m.isReset[b] != 0) {
      const std::int64_t lo = em.predicted(b) - W;
      em.row(b, lo, win, cur.data());
      double s = 0.0;
      for (double x : cur) {
        s += x;
      }
      for (double& x : cur) {
        x /= s;
      }
      prevLo = lo;
      prev.swap(cur);
      continue;
    }
    const std::int64_t c = m.countsEff[sample];
    const double ed = an::expectedDelta(m, c, kFloor);
    const std::int64_t lo = prevLo + argmaxOf(prev) + c + static_cast<std::int64_t>(std::llround(ed)) - W;
    em.row(b, lo, win, e.data());
    const an::SlipStepSample here{sample, m.tB[b], m.countsEff.data()};
    double sum = 0.0;
    for (int i = 0; i < win; ++i) {
      double x = 0.0;
      for (int j = 0; j < win; ++j) {
        if (!(prev[j] > 1e-13)) {
          continue;
        }
        const std::int64_t d = (lo + i) - (prevLo + j) - c;  // true pulses c + d
        if (d < -H || d > H || c + d < 0) {
          continue;
        }
        x += prev[j] * m.pulseSlips.pmf(here, prevLo + j + 1, c + d, kFloor)[d + H];
      }
      cur[i] = x * e[i];
      sum += cur[i];
    }
    std::vector<double> ec(3 * tw), pc(tw, 0.0);
    const std::int64_t eLo = prevLo + c - 2 * H;
    em.row(b, eLo, 3 * tw, ec.data());
    double total = 0.0;
    for (int dc = -H; dc <= H; ++dc) {
      const std::int64_t cc = c + dc;
      for (int j = 0; j < win && cc >= 0; ++j) {
        if (!(prev[j] > 1e-12)) {
          continue;
        }
        for (int dd = -H; dd <= H; ++dd) {
          const std::int64_t mTrue = cc + dd;
          const std::int64_t k = prevLo + j + mTrue - eLo;
          if (mTrue < 0 || k < 0 || k >= 3 * tw) {
            continue;
          }
          pc[dc + H] += prev[j] * m.pulseSlips.pmf(here, prevLo + j + 1, mTrue, kFloor)[dd + H] * ec[k];
        }
      }
      total += pc[dc + H];
    }
    double h = 0.0;
    for (double p : pc) {
      if (p > 0.0 && total > 0.0) {
        h -= p / total * std::log(p / total);
      }
    }
    out.entropy.push_back(h);
    if (brute != nullptr) {
      brute->push_back(bruteForceEntropy(m, em, b, here, prev, prevLo, c));
    }
    sum = sum > 0.0 ? sum : 1e-300;
    out.logLik += std::log(sum);
    out.nll.push_back(-std::log(sum));
    const double inv = 1.0 / sum;
    for (double& x : cur) {
      x *= inv;
    }
    prevLo = lo;
    prev.swap(cur);
    ++sample;
  }
  return out;
}

/// The dense Viterbi path (the first of equal predecessors wins).
std::vector<std::int64_t> denseViterbi(an::Engine::Impl& m, const an::Emission& em) {
  const int H = m.deltaHalf;
  const int W = m.stateHalf;
  const int win = 2 * W + 1;
  std::vector<double> prev(win), cur(win), e(win);
  std::vector<std::vector<int>> back(m.nBoundaries, std::vector<int>(win, 0));
  std::vector<std::int64_t> winLo(m.nBoundaries, 0);
  std::int64_t prevLo = 0;
  std::size_t sample = 0;
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    if (m.isReset[b] != 0) {
      const std::int64_t lo = em.predicted(b) - W;
      em.row(b, lo, win, prev.data());
      winLo[b] = prevLo = lo;
      continue;
    }
    const std::int64_t c = m.countsEff[sample];
    const int best = argmaxOf(prev);
    const std::int64_t lo =
        prevLo + best + c + static_cast<std::int64_t>(std::llround(an::expectedDelta(m, c, kFloor))) - W;
    em.row(b, lo, win, e.data());
    const an::SlipStepSample here{sample, m.tB[b], m.countsEff.data()};
    double mx = 0.0;
    for (int i = 0; i < win; ++i) {
      double x = 0.0;
      int arg = best;
      for (int j = 0; j < win; ++j) {
        const std::int64_t d = (lo + i) - (prevLo + j) - c;
        if (!(prev[j] > 1e-24) || d < -H || d > H || c + d < 0) {
          continue;
        }
        const double v = prev[j] * m.pulseSlips.pmf(here, prevLo + j + 1, c + d, kFloor)[d + H];
        if (v > x) {
          x = v;
          arg = j;
        }
      }
      cur[i] = x * e[i];
      back[b][i] = arg;
      mx = std::max(mx, cur[i]);
    }
    const double inv = 1.0 / mx;
    for (double& x : cur) {
      x *= inv;
    }
    winLo[b] = prevLo = lo;
    prev.swap(cur);
    ++sample;
  }
  std::vector<std::int64_t> path(m.nBoundaries);
  int s = argmaxOf(prev);
  for (std::size_t b = m.nBoundaries; b-- > 0;) {
    path[b] = winLo[b] + s;
    s = b > 0 ? back[b][s] : s;
  }
  return path;
}

/// c0 pulses per sample over n samples, frozen at the samples in `freezes` (0, then the
/// catch-up of every frozen sample before it).
std::vector<std::int64_t> latchCounts(std::int64_t c0, std::size_t n, const std::vector<std::size_t>& freezes) {
  std::vector<std::int64_t> counts(n, c0);
  for (std::size_t f : freezes) {
    counts[f + 1] += counts[f];
    counts[f] = 0;
  }
  return counts;
}

/// 200 samples frozen at 40 and 110 and twice in a row at 160 and 161: a freeze in 50 samples.
std::vector<std::int64_t> latchCounts(std::int64_t c0) { return latchCounts(c0, 200, {40, 110, 160, 161}); }

/// A latch log with these counts, and the true trajectory they were counted from.
struct LatchLog {
  std::unique_ptr<fx::ModelTerm> term = an::makeTerm("freezing_latch");
  std::vector<double> offsets;
  std::vector<double> u, speed;
  an::Engine::Impl m;
  std::unique_ptr<fx::ModelTerm> extra;
  /// With `alsoValue`: effect `alsoName` too, its `alsoKey` fixed at that value (missed pulses' p by default).
  LatchLog(int p, std::int64_t c0, const std::vector<std::int64_t>& counts, const char* alsoValue = nullptr,
           const char* alsoName = "missed_pulses", const char* alsoKey = "p") {
    const std::size_t n = counts.size();
    m = an::test::makeImpl(p, 0.1, n, counts);
    offsets.assign(static_cast<std::size_t>(p), 0.0);
    for (std::size_t b = 0; b <= n; ++b) {
      u.push_back(0.37 + static_cast<double>(c0) * static_cast<double>(b));
      speed.push_back(static_cast<double>(c0) / 0.1);
    }
    EXPECT_EQ(term->setFixed(fx::Params(std::map<std::string, std::string>{{"p", "0.01"}})), "");
    term->contribute(m.slots);
    if (alsoValue != nullptr) {
      extra = an::makeTerm(alsoName);
      EXPECT_EQ(extra->setFixed(fx::Params(std::map<std::string, std::string>{{alsoKey, alsoValue}})), "");
      extra->contribute(m.slots);
    }
    an::prepareSlips(m);
  }
  an::Emission em() const { return an::Emission{&m, an::Geometry{&offsets, m.P}, &u, &speed, kFloor}; }
};

void expectSameAsDense(int p, std::int64_t c0) {
  LatchLog log(p, c0, latchCounts(c0));
  ASSERT_TRUE(log.m.pulseSlips.active());
  ASSERT_GE(log.m.stateHalf, 2 * c0);  // the window holds the catch-up of a run of two
  const an::Emission em = log.em();
  const DenseOut ref = denseForward(log.m, em);
  std::vector<double> nll(log.m.nSamples), ent(log.m.nSamples);
  an::ForwardOut fo;
  fo.nll = &nll;
  fo.entropy = &ent;
  an::runForward(log.m, em, kFloor, fo);
  EXPECT_EQ(fo.logLik, ref.logLik);
  for (std::size_t i = 0; i < nll.size(); ++i) {
    EXPECT_EQ(nll[i], ref.nll[i]) << "sample " << i;
    EXPECT_EQ(ent[i], ref.entropy[i]) << "sample " << i;
  }
  // the freezes are explained by the latch, not by the floor
  EXPECT_GT(fo.logLik, 5.0 * std::log(0.01) - 1.0);
  an::runViterbi(log.m, em, kFloor);
  EXPECT_EQ(log.m.path, denseViterbi(log.m, em));
  for (std::size_t b = 0; b < log.m.nBoundaries; ++b) {
    EXPECT_EQ(log.m.path[b], static_cast<std::int64_t>(std::floor(log.u[b]))) << "boundary " << b;
  }
}

/// One forward pass over `log` with PulseSlips' counters reset just before it, for the tests that
/// read them after it; with `withEntropy` the pass computes the noise floor's predictive sums too.
void countedForward(LatchLog& log, bool withEntropy) {
  const an::Emission em = log.em();
  std::vector<double> ent(log.m.nSamples);
  an::ForwardOut fo;
  if (withEntropy) {
    fo.entropy = &ent;
  }
  log.m.pulseSlips.resetWork();
  an::runForward(log.m, em, kFloor, fo);
}

/// What the tables' rows cost in one forward pass with the noise floor over the 360-pulse latch
/// log: how many rows PulseSlips counts by `rows` (rowsFilled, pmfRowsComputed), its counter `count`
/// per row, and the slips of a dense row (2H + 1).
struct RowCost {
  double rows = 0.0;
  double perRow = 0.0;
  int width = 0;
};
using Counter = std::size_t (an::PulseSlips::*)() const;
RowCost countedRows(Counter rows, Counter count) {
  LatchLog log(36, 360, latchCounts(360));
  countedForward(log, true);
  const an::PulseSlips& ps = log.m.pulseSlips;
  RowCost c;
  c.rows = static_cast<double>((ps.*rows)());
  c.perRow = c.rows > 0.0 ? static_cast<double>((ps.*count)()) / c.rows : 0.0;
  c.width = 2 * log.m.deltaHalf + 1;
  return c;
}

/// The forward pass's work on a latch log (PulseSlips::work()).
double work(int p, std::int64_t c0, const std::vector<std::int64_t>& counts) {
  LatchLog log(p, c0, counts);
  countedForward(log, false);
  return static_cast<double>(log.m.pulseSlips.work());
}

/// The work of a sample, past the first boundary's (every state of the window carries the
/// emission floor there): 200 more samples with `freezes` in them.
double workPerSample(int p, std::int64_t c0, const std::vector<std::size_t>& freezes) {
  std::vector<std::size_t> longer = freezes;
  for (std::size_t f : freezes) {
    longer.push_back(f + 200);
  }
  return (work(p, c0, latchCounts(c0, 400, longer)) - work(p, c0, latchCounts(c0, 200, freezes))) / 200.0;
}

}  // namespace

TEST(PulseForward, LatchAt300RpmEqualsTheDenseAlgorithm) { expectSameAsDense(18, 9); }

TEST(PulseForward, LatchAt1000RpmEqualsTheDenseAlgorithm) { expectSameAsDense(36, 60); }

TEST(PulseForward, LatchNoiseFloorWithAWideJitterSumsEveryCountThatCarriesWeight) {
  // 2 pulses per sample with a sampling jitter of 4 pulse spacings: the logged count spreads by
  // 4 sqrt 2 spacings, beyond the slips' reach H (10: the latch's catch-up of 6), so the
  // predictive sum must reach 10 sd (entropyReach(), 40 counts) as the dense forward pass's does.
  // Summed within +-H (main 6612a2f) the noise floor came out 2.389 nats against the brute
  // force's 2.446, one sample 0.69 nats low. The emission floor is 1e-15 here, so that the counts
  // far out add nothing visible.
  LatchLog log(18, 2, latchCounts(2));
  log.m.slots.coherentJitterSec = 4.0 / log.speed[0];
  const an::Emission em{&log.m, an::Geometry{&log.offsets, log.m.P}, &log.u, &log.speed, 1e-15};
  ASSERT_TRUE(log.m.pulseSlips.active());
  ASSERT_GT(an::entropyReach(em, 1, log.m.deltaHalf), 3 * log.m.deltaHalf);
  std::vector<double> brute;
  (void)denseForward(log.m, em, &brute);
  std::vector<double> nll(log.m.nSamples), ent(log.m.nSamples);
  an::ForwardOut fo;
  fo.nll = &nll;
  fo.entropy = &ent;
  an::runForward(log.m, em, kFloor, fo);
  // left out: the states below kEntropyPrune and the mass beyond 10 sd (1.5e-12 on average),
  // each ~1e-12 of the sum, ~1e-10 nats
  double worst = 0.0;
  double floor = 0.0;
  double bruteFloor = 0.0;
  for (std::size_t i = 0; i < ent.size(); ++i) {
    EXPECT_NEAR(ent[i], brute[i], 1e-9) << "sample " << i;
    worst = std::max(worst, std::fabs(ent[i] - brute[i]));
    floor += ent[i] / static_cast<double>(ent.size());
    bruteFloor += brute[i] / static_cast<double>(ent.size());
  }
  EXPECT_NEAR(floor, bruteFloor, 1e-9);
  std::cout << "noise floor " << floor << " nats, brute force " << bruteFloor << "; largest difference of a sample "
            << worst << " nats\n";
}

TEST(PulseForward, LatchNoiseFloorReadsEachTrueCountsRowOncePerLoggedCount) {
  // the predictive sum of a sample reads the rows of the true counts c - 2H..c + 2H. With the
  // latch every previous state reads the same row for a true count, and a sample of the same
  // logged count and history class as the one before reads the same rows again: they are read
  // once per change of the logged count or class, not once per previous state with weight and
  // sample (main 6612a2f: 4H + 1 per active state and sample, with several states active after
  // each sample, the floor's slips; the sums, and so the entropies, stay those of the dense
  // algorithm, PulseForward.LatchAt*EqualsTheDenseAlgorithm)
  LatchLog log(36, 360, latchCounts(360));
  countedForward(log, true);
  const double perSample = static_cast<double>(log.m.pulseSlips.pmfLookups()) / static_cast<double>(log.m.nSamples);
  const double perCount = 4.0 * log.m.deltaHalf + 1.0;
  EXPECT_LT(perSample, 0.25 * perCount) << perSample << " row lookups per sample, " << perCount << " true counts";
  std::cout << "noise floor: " << perSample << " row lookups per sample (" << perCount << " true counts a sample)\n";
}

TEST(PulseForward, LatchTablesKeepOnlyTheSlipsThatCarryWeight) {
  // a latch row has a few slips with weight (no slip, the floor's six, the freeze's count, the
  // catch-up's three), yet each row of the tables kept all 2H + 1 (main b4ab539: 1 453 doubles a
  // row at 360 pulses per sample, about 75 MB per forward pass, allocated and zeroed by every
  // pass since the latch's p changes the rows). Kept as the list of the slips above
  // kNegligibleSlip, the same values the steps read (the sums stay the dense algorithm's,
  // PulseForward.LatchAt*EqualsTheDenseAlgorithm)
  const RowCost c = countedRows(&an::PulseSlips::rowsFilled, &an::PulseSlips::valuesKept);
  ASSERT_GT(c.rows, 0.0);
  EXPECT_LT(c.perRow, 32.0) << c.perRow << " values kept per row, " << c.width << " slips a row";
  std::cout << "tables: " << c.rows << " rows filled, " << c.perRow << " values kept per row (" << c.width
            << " slips a row)\n";
}

TEST(PulseForward, LatchStepReadsItsReachedStatesOnceAfterItsSums) {
  // after a step's sums its reached states (a freeze's catch-up reaches as far as the count, 360
  // states here) were read three times: to normalise them, then by the next step for its argmax
  // and for its active states (main b4ab539: 3 loops a sample). The normalisation finds both on
  // the values it writes, in the same order (the same first state of the largest weight, the
  // same active states; PulseForward.LatchAt*EqualsTheDenseAlgorithm)
  LatchLog log(36, 360, latchCounts(360));
  countedForward(log, false);
  const double perSample = static_cast<double>(log.m.pulseSlips.scans()) / static_cast<double>(log.m.nSamples);
  EXPECT_LT(perSample, 1.1) << perSample << " loops over the reached states a sample";
  std::cout << "steps: " << perSample << " loops over the reached states a sample\n";
}

TEST(PulseForward, LatchTableRowPassesOverItsDenseSlipsOnce) {
  // a latch's p changes every row, so each forward pass computes them again: the channel writes a
  // dense row of 2H + 1 slips (1 453 at 360 pulses per sample), which was cleared, floored and
  // then searched for the slips to keep, three loops over it (main 6fa7e17: 3 a row). Floored
  // and listed in one loop that also clears it for the next row, it is read once; the values are
  // the same (PulseForward.LatchAt*EqualsTheDenseAlgorithm)
  const RowCost c = countedRows(&an::PulseSlips::pmfRowsComputed, &an::PulseSlips::densePasses);
  ASSERT_GT(c.rows, 0.0);
  EXPECT_LE(c.perRow, 1.0) << c.perRow << " loops over the dense row per row computed";
  std::cout << "tables: " << c.rows << " rows computed, " << c.perRow << " loops over each dense row of " << c.width
            << " slips\n";
}

TEST(PulseForward, LatchTableRowFloorsOnlyTheSlipsThatAreNotZero) {
  // the one loop over a row's 2H + 1 slips floored and tested every one (7a1aed3: 1 453 values a
  // row at 360 pulses per sample), although the channel writes a few (a latch row: no slip, the
  // freeze's count, the catch-up's three) and the floor adds six: outside the floor's slips a 0
  // stays 0, below kNegligibleSlip, so those are skipped; the row's values are the same
  // (PulseForward.LatchAt*EqualsTheDenseAlgorithm)
  const RowCost c = countedRows(&an::PulseSlips::pmfRowsComputed, &an::PulseSlips::denseValues);
  ASSERT_GT(c.rows, 0.0);
  EXPECT_LT(c.perRow, 32.0) << c.perRow << " values floored per row";
  std::cout << "tables: " << c.perRow << " values floored per row of " << c.width << " slips\n";
}

TEST(PulseForward, LatchTableRowPassesOverItsZerosFourAtATime) {
  // fillRow() tested each of a row's 2H + 1 slips for where the channels wrote (bce8e83: 1 446 tests
  // a row at 360 pulses per sample, the slips outside the floor's; 16 % of the CPU time of the
  // grid's freezing_latch_P36_6000rpm.csv), although a latch row has a few: four slips at a time
  // are tested for a bit set, and only a group with one is tested slip by slip. The rows are the
  // same (PulseForward.LatchAt*EqualsTheDenseAlgorithm)
  const RowCost c = countedRows(&an::PulseSlips::pmfRowsComputed, &an::PulseSlips::zeroTests);
  ASSERT_GT(c.rows, 0.0);
  EXPECT_LT(c.perRow, 0.35 * c.width) << c.perRow << " tests per row of " << c.width << " slips";
  std::cout << "tables: " << c.perRow << " zero tests per row of " << c.width << " slips\n";
}

TEST(PulseForward, LatchStepFindsTheStatesASlipTakesIntoTheWindowWithoutSearching) {
  // a step with a shared row finds, for each of its slips, the run of active states it takes into
  // the window; the run is every active state unless the slip carries the cluster across an edge
  // of the window, yet it was found by two binary searches per slip and step (main 6fa7e17: 2 per
  // slip). The ends are tested first, and searched only where the run is cut: the same runs
  // (PulseForward.LatchAt*EqualsTheDenseAlgorithm)
  LatchLog log(36, 360, latchCounts(360));
  countedForward(log, false);
  const double slips = static_cast<double>(log.m.pulseSlips.sharedSlips());
  ASSERT_GT(slips, 0.0);
  const double perSlip = static_cast<double>(log.m.pulseSlips.tapSearches()) / slips;
  EXPECT_LT(perSlip, 0.5) << perSlip << " searches a slip";
  std::cout << "steps: " << slips / static_cast<double>(log.m.nSamples) << " slips of shared rows a sample, " << perSlip
            << " searches for the states each reaches\n";
}

TEST(PulseForward, LatchWithMissedPulsesIsWithinTheTruncationBound) {
  // missed pulses (a binomial, non-zero at every slip) convolved into the latch's rows: the steps
  // drop the entries below kNegligibleSlip; each sample's probability S_n may then be off by at
  // most (2H + 1) kNegligibleSlip / S_n relative, the log-likelihood by the sum of those
  LatchLog log(36, 60, latchCounts(60), "0.001");
  const an::Emission em = log.em();
  const DenseOut ref = denseForward(log.m, em);
  std::vector<double> nll(log.m.nSamples), ent(log.m.nSamples);
  an::ForwardOut fo;
  fo.nll = &nll;
  fo.entropy = &ent;
  log.m.pulseSlips.resetWork();
  an::runForward(log.m, em, kFloor, fo);
  const double drop = (2.0 * log.m.deltaHalf + 1.0) * an::PulseSlips::kNegligibleSlip;
  double bound = 0.0;
  for (std::size_t i = 0; i < nll.size(); ++i) {
    const double perSample = drop / std::exp(-ref.nll[i]);
    EXPECT_LE(std::fabs(nll[i] - ref.nll[i]), perSample + 1e-15 * ref.nll[i]) << "sample " << i;
    EXPECT_NEAR(ent[i], ref.entropy[i], 1e-12) << "sample " << i;
    bound += perSample;
  }
  EXPECT_LT(bound, 1e-20);  // far below any printed digit
  EXPECT_LE(std::fabs(fo.logLik - ref.logLik), bound + 1e-14 * std::fabs(ref.logLik));
  an::runViterbi(log.m, em, kFloor);
  EXPECT_EQ(log.m.path, denseViterbi(log.m, em));
  // and the rows stay sparse: the work stays within a small factor of the latch's alone (without
  // the truncation every row would hold all 2H + 1 slips)
  const double withMissed = static_cast<double>(log.m.pulseSlips.work());
  const double latchAlone = work(36, 60, latchCounts(60));
  EXPECT_LT(withMissed, 3.0 * latchAlone)
      << "work " << withMissed << " with missed pulses, " << latchAlone << " without";
  std::cout << "work " << withMissed << " with missed pulses, " << latchAlone << " without; bound " << bound
            << " nats\n";
}

TEST(PulseForward, LatchWithMissedPulsesRowsAreTheChannelsConvolved) {
  // the rows of the latch with missed pulses against the two channels' pmfs convolved here, slip
  // by slip as the dense loop does (i, then j, increasing) and floored: every value to the last bit,
  // in pmf() (the dense reference) and in pmfRow() (the steps' rows), whatever the tables keep
  LatchLog log(36, 60, latchCounts(60), "0.001");
  countedForward(log, true);  // the tables as a forward pass leaves them
  const std::vector<const fx::SlipChannel*>& slips = log.m.slots.slips;
  ASSERT_EQ(slips.size(), 2U);
  ASSERT_EQ(slips[1]->scope(), fx::SlipScope::Count);
  const int H = log.m.deltaHalf;
  const auto width = static_cast<std::size_t>(2 * H + 1);
  const double keep = 1.0 - kFloor * 2.0 * an::kBaseHalfWidth;
  // samples of each history class: no zero before, one (after the freeze at 40), two (at 162)
  for (std::size_t n : {std::size_t{5}, std::size_t{41}, std::size_t{162}}) {
    for (std::int64_t mTrue : {std::int64_t{0}, std::int64_t{1}, std::int64_t{59}, std::int64_t{60}, std::int64_t{121},
                               std::int64_t{2 * H}}) {
      fx::SlipSample ss;
      ss.sample = n;
      ss.tSec = log.m.tB[n + 1];
      ss.firstPulse = 100;
      ss.truePulses = mTrue;
      ss.pulsesPerRev = log.m.P;
      ss.tsSec = log.m.ts;
      ss.counts = log.m.countsEff.data();
      std::vector<double> a(width, 0.0), b(width, 0.0), ref(width, 0.0);
      slips[0]->deltaPmfAt(ss, H, a.data());
      slips[1]->deltaPmfAt(ss, H, b.data());
      for (int i = -H; i <= H; ++i) {
        for (int j = std::max(-H, -H - i); j <= std::min(H, H - i); ++j) {
          ref[static_cast<std::size_t>(i + j + H)] +=
              a[static_cast<std::size_t>(i + H)] * b[static_cast<std::size_t>(j + H)];
        }
      }
      for (int i = -H; i <= H; ++i) {
        double& x = ref[static_cast<std::size_t>(i + H)];
        x = keep * x + ((i != 0 && std::abs(i) <= an::kBaseHalfWidth) ? kFloor : 0.0);
      }
      const an::SlipStepSample here{n, ss.tSec, log.m.countsEff.data()};
      const double* dense = log.m.pulseSlips.pmf(here, ss.firstPulse, mTrue, kFloor);
      const an::PulseSlips::Row& row = log.m.pulseSlips.pmfRow(here, ss.firstPulse, mTrue, kFloor);
      std::size_t t = 0;
      for (std::size_t k = 0; k < width; ++k) {
        EXPECT_EQ(dense[k], ref[k]) << "sample " << n << ", " << mTrue << " pulses, slip " << static_cast<int>(k) - H;
        if (ref[k] > an::PulseSlips::kNegligibleSlip) {
          ASSERT_LT(t, row.nz.size());
          EXPECT_EQ(row.nz[t], static_cast<int>(k));
          EXPECT_EQ(row.v[t], ref[k]) << "sample " << n << ", " << mTrue << " pulses, slip " << static_cast<int>(k) - H;
          ++t;
        }
      }
      EXPECT_EQ(t, row.nz.size());
    }
  }
}

TEST(PulseForward, LatchWithMissedPulsesComputesTheBinomialOncePerTrueCount) {
  // missed pulses (scope Count) convolved into the latch's rows: its binomial depends on the true
  // pulses alone, yet every row computed it again, one for each history class and true count the
  // steps asked for (main 13651da: one a row, 3 lgamma and an exp per slip; at 360 pulses a sample
  // the binomial and its exp's underflow were a quarter of the whole diagnosis's CPU time). Kept
  // per true count for the tables' generation, it is computed once; the rows are the same
  // (PulseForward.LatchWithMissedPulsesRowsAreTheChannelsConvolved)
  LatchLog log(36, 60, latchCounts(60), "0.001");
  countedForward(log, true);
  const double rows = static_cast<double>(log.m.pulseSlips.pmfRowsComputed());
  ASSERT_GT(rows, 0.0);
  const double perRow = static_cast<double>(log.m.pulseSlips.countPmfsComputed()) / rows;
  EXPECT_LT(perRow, 0.75) << perRow << " binomials computed per row";
  std::cout << "tables: " << rows << " rows computed, " << perRow << " binomials per row\n";
}

namespace {

/// A slip channel that forwards to another and keeps SlipChannel's default traits (scope Count,
/// dependsOnCount() true): the tables keep its pmf per true count, the reference for one that
/// says its pmf does not depend on the count.
class PerCountCopy final : public fx::SlipChannel {
 public:
  explicit PerCountCopy(const fx::SlipChannel* of) : of_(of) {}
  void deltaPmf(std::int64_t m, double ts, int h, double* pmf) const override { of_->deltaPmf(m, ts, h, pmf); }
  double deltaSpread(std::int64_t m, double ts) const override { return of_->deltaSpread(m, ts); }

 private:
  const fx::SlipChannel* of_;
};

}  // namespace

TEST(PulseForward, LatchWithSpuriousPulsesComputesThePoissonOnce) {
  // spurious pulses (scope Count) beside the latch: its Poisson of extra pulses does not depend on
  // the true count (SpuriousChannel::dependsOnCount() false), yet the tables computed and kept one
  // per true count the rows asked for (main d89fb8c). Kept once for the tables' generation: one
  // computed, and the forward pass (likelihood, each sample's error and entropy) and Viterbi's path
  // the same to the last bit as with the same channel kept per true count
  LatchLog once(36, 60, latchCounts(60), "5", "spurious_pulses", "rate");
  LatchLog perCount(36, 60, latchCounts(60), "5", "spurious_pulses", "rate");
  ASSERT_EQ(perCount.m.slots.slips.size(), 2U);
  ASSERT_FALSE(perCount.m.slots.slips[1]->dependsOnCount());
  const PerCountCopy copy(perCount.m.slots.slips[1]);
  perCount.m.slots.slips[1] = &copy;
  an::prepareSlips(perCount.m);
  ASSERT_EQ(perCount.m.deltaHalf, once.m.deltaHalf);
  struct Pass {
    double logLik = 0.0;
    std::vector<double> nll, ent;
    std::size_t pmfs = 0;
  };
  const auto run = [](LatchLog& log) {
    Pass p;
    p.nll.resize(log.m.nSamples);
    p.ent.resize(log.m.nSamples);
    an::ForwardOut fo;
    fo.nll = &p.nll;
    fo.entropy = &p.ent;
    log.m.pulseSlips.resetWork();
    an::runForward(log.m, log.em(), kFloor, fo);
    p.logLik = fo.logLik;
    p.pmfs = log.m.pulseSlips.countPmfsComputed();
    an::runViterbi(log.m, log.em(), kFloor);
    return p;
  };
  const Pass a = run(once);
  const Pass b = run(perCount);
  EXPECT_EQ(a.pmfs, 1U) << "Poisson pmfs computed in one forward pass";
  EXPECT_GT(b.pmfs, 10U) << "kept per true count";
  EXPECT_EQ(a.logLik, b.logLik);
  EXPECT_EQ(a.nll, b.nll);
  EXPECT_EQ(a.ent, b.ent);
  EXPECT_EQ(once.m.path, perCount.m.path);
  std::cout << "Poisson pmfs computed in a forward pass: " << a.pmfs << " (per true count: " << b.pmfs << ")\n";
}

namespace {

/// One forward pass over `log` (no per-sample outputs) with ForwardOut::abandonBelow = `below`:
/// its log-likelihood and PulseSlips' work.
std::pair<double, std::size_t> passBelow(LatchLog& log, double below) {
  an::ForwardOut fo;
  fo.abandonBelow = below;
  log.m.pulseSlips.resetWork();
  an::runForward(log.m, log.em(), kFloor, fo);
  return {fo.logLik, log.m.pulseSlips.work()};
}

}  // namespace

TEST(PulseForward, LatchPassThatCannotReachItsTargetStopsAndOneThatCanIsExact) {
  // a ranking's or a scan's scores (initial_fits.cpp) keep only the best: the dense pass stops one
  // that cannot end above ForwardOut::abandonBelow, but the pass by pulse (main d89fb8c) ran every
  // sample whatever the target. Stopped when the samples left cannot lift it to the target (each
  // adds at most the log of its largest transition row sum plus that of its largest emission): a
  // target above the likelihood gives -inf after a part of the work; one below it, the likelihood
  // to the last bit, with the same work. With missed and with spurious pulses beside the latch too
  for (const char* also : {"", "missed_pulses", "spurious_pulses"}) {
    const bool with = also[0] != '\0';
    LatchLog log(36, 60, latchCounts(60), with ? "0.001" : nullptr, with ? also : "missed_pulses",
                 std::string(also) == "spurious_pulses" ? "rate" : "p");
    const auto [ll, work] = passBelow(log, -std::numeric_limits<double>::infinity());
    ASSERT_TRUE(std::isfinite(ll)) << also;
    const auto [llBelow, workBelow] = passBelow(log, ll - 1e-6);
    EXPECT_EQ(llBelow, ll) << also;
    EXPECT_EQ(workBelow, work) << also;
    const auto [llAbove, workAbove] = passBelow(log, ll + 1.0);
    EXPECT_EQ(llAbove, -std::numeric_limits<double>::infinity()) << also;
    EXPECT_LT(workAbove, work) << also;
    // a target far above: stopped at its first samples
    const auto [llFar, workFar] = passBelow(log, ll + 1000.0);
    EXPECT_EQ(llFar, -std::numeric_limits<double>::infinity()) << also;
    EXPECT_LT(static_cast<double>(workFar), 0.1 * static_cast<double>(work)) << also;
    std::cout << (with ? also : "latch alone") << ": log-likelihood " << ll << ", work " << work
              << "; target 1 nat above: stopped after " << workAbove << ", 1000 above: after " << workFar << "\n";
  }
}

TEST(PulseForward, LatchWorkPerSampleDoesNotGrowWithTheCount) {
  // 9 and 360 pulses per sample (300 rpm P 18, 6000 rpm P 36): the window grows 40-fold. A
  // sample the latch did not freeze costs the same at both (its row: no slip and the floor's
  // few); a freeze costs in proportion to the count (the emission floor leaves every true count
  // of the frozen sample some weight, about 1e-6 each), so at the generator's p = 0.01 the work
  // per sample stays within a small factor
  const double slow = workPerSample(18, 9, {});
  const double fast = workPerSample(36, 360, {});
  EXPECT_EQ(fast, slow);
  const double slowLatch = workPerSample(18, 9, {50, 150});
  const double fastLatch = workPerSample(36, 360, {50, 150});
  EXPECT_LT(fastLatch, 5.0 * slowLatch) << "work per sample " << slowLatch << " at 9 pulses, " << fastLatch
                                        << " at 360";
  std::cout << "work per sample: " << slow << " at 9 and 360 pulses without a freeze; with one in 100, " << slowLatch
            << " at 9 and " << fastLatch << " at 360\n";
}

namespace {

/// The back pointers Viterbi keeps (m.back's entries) on a latch log.
double backPointers(int p, std::int64_t c0, const std::vector<std::int64_t>& counts) {
  LatchLog log(p, c0, counts);
  an::runViterbi(log.m, log.em(), kFloor);
  return static_cast<double>(log.m.back.size());
}

/// The back pointers of a sample, past the first boundary's: 200 more samples with `freezes`.
double backPointersPerSample(int p, std::int64_t c0, const std::vector<std::size_t>& freezes) {
  std::vector<std::size_t> longer = freezes;
  for (std::size_t f : freezes) {
    longer.push_back(f + 200);
  }
  return (backPointers(p, c0, latchCounts(c0, 400, longer)) - backPointers(p, c0, latchCounts(c0, 200, freezes))) /
         200.0;
}

}  // namespace

TEST(PulseForward, LatchViterbiBackPointersFollowTheStatesNotTheWindow) {
  // a dense row of back pointers per boundary holds the whole window, 2H + 1 entries (1 453 at
  // 360 pulses per sample: 2.9 GB at a million samples); kept only where a step reached, a sample
  // the latch did not freeze keeps the same few at 9 and at 360 pulses per sample, and a freeze
  // in 100 samples (the window of states it reaches spans its count) stays within a small factor
  const double slow = backPointersPerSample(18, 9, {});
  const double fast = backPointersPerSample(36, 360, {});
  EXPECT_EQ(fast, slow);
  EXPECT_LT(slow, 20.0);
  const double slowLatch = backPointersPerSample(18, 9, {50, 150});
  const double fastLatch = backPointersPerSample(36, 360, {50, 150});
  EXPECT_LT(fastLatch, 5.0 * slowLatch) << "back pointers per sample " << slowLatch << " at 9 pulses, " << fastLatch
                                        << " at 360";
  std::cout << "back pointers per sample: " << slow << " at 9 and " << fast << " at 360 pulses without a freeze; "
            << "with one in 100, " << slowLatch << " at 9 and " << fastLatch << " at 360\n";
}
