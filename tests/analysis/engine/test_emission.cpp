// The emission (src/analysis/emission.hpp): the distribution of the true pulse index A_b at one
// boundary, sharp, spread as a whole (sampling jitter) or pulse by pulse (edge jitter), against
// direct integration and enumeration.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <gtest/gtest.h>
#include <random>
#include <utility>
#include <vector>

#include "debounce.hpp"
#include "emission.hpp"
#include "engine_fixture.hpp"

namespace an = rwtacho::analysis;

namespace {

constexpr int kP = 8;
constexpr double kFloor = 1e-9;

struct EmissionTest : ::testing::Test {
  std::vector<double> offsets{0.1, -0.15, 0.0, 0.2, -0.05, 0.12, -0.22, 0.04};
  an::Geometry g{&offsets, kP};
  an::Engine::Impl m = an::test::makeImpl(kP, 0.1, 3);
  std::vector<double> u{0.3, 40.62, 81.05, 121.5};
  std::vector<double> speed{400.0, 400.0, 400.0, 400.0};  // spacings per second
  an::Emission em() const { return an::Emission{&m, g, &u, &speed, kFloor}; }
};

/// P(lo <= X < hi) for X ~ N(0, sig) by Simpson's rule on the density (not the erfc the engine uses).
double normalMass(double lo, double hi, double sig) {
  lo = std::max(lo, -12.0 * sig);
  hi = std::min(hi, 12.0 * sig);
  if (!(hi > lo)) {
    return 0.0;
  }
  const int n = 4000;
  const double h = (hi - lo) / n;
  double s = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double x = lo + i * h;
    const double f = std::exp(-0.5 * x * x / (sig * sig)) / (sig * std::sqrt(2.0 * M_PI));
    s += f * ((i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0));
  }
  return s * h / 3.0;
}

}  // namespace

TEST_F(EmissionTest, SharpBoundaryIsThePulseIndexAtU) {
  std::vector<double> e(7);
  const std::int64_t at = g.index(u[2]);
  em().row(2, at - 3, 7, e.data());
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(e[static_cast<std::size_t>(i)], i == 3 ? 1.0 : kFloor);
  }
  EXPECT_EQ(em().predicted(2), at);
}

TEST_F(EmissionTest, SamplingJitterSpreadsTheWholeBoundary) {
  m.slots.coherentJitterSec = 0.0008;  // 0.32 spacings at 400 spacings/s
  const double sig = 0.0008 * 400.0;
  const std::int64_t lo = g.index(u[1]) - 4;
  std::vector<double> e(9);
  em().row(1, lo, 9, e.data());
  double widest = 0.0;
  for (int k = 0; k < kP; ++k) {
    widest = std::max(widest, g.pos(k + 1) - g.pos(k));
  }
  const double bound = em().maxProbability(1, widest);
  for (int i = 0; i < 9; ++i) {
    // A = a when pos(a) <= u + noise < pos(a + 1)
    const std::int64_t a = lo + i;
    const double want = std::max(normalMass(g.pos(a) - u[1], g.pos(a + 1) - u[1], sig), kFloor);
    EXPECT_NEAR(e[static_cast<std::size_t>(i)], want, 1e-9) << "a " << a;
    EXPECT_LE(e[static_cast<std::size_t>(i)], bound);
  }
  EXPECT_LT(bound, 1.0);
}

TEST_F(EmissionTest, EdgeJitterMovesEachPulseOnItsOwn) {
  m.slots.edgeJitterSec = 0.001;  // 0.4 spacings
  const double sig = 0.4;
  const std::int64_t c = g.index(u[3]);
  // enumerate which of the pulses c-7..c+7 fall at or before u (those further away always / never)
  const int n = 15;
  const std::int64_t first = c - 7;
  std::vector<double> q(n);
  for (int i = 0; i < n; ++i) {
    q[static_cast<std::size_t>(i)] = normalMass(-1e9, u[3] - g.pos(first + i), sig);
  }
  std::vector<double> byA(n + 1, 0.0);
  for (int mask = 0; mask < (1 << n); ++mask) {
    double p = 1.0;
    int k = 0;
    for (int i = 0; i < n; ++i) {
      const bool in = ((mask >> i) & 1) != 0;
      p *= in ? q[static_cast<std::size_t>(i)] : 1.0 - q[static_cast<std::size_t>(i)];
      k += in ? 1 : 0;
    }
    byA[static_cast<std::size_t>(k)] += p;  // A = first - 1 + k
  }
  std::vector<double> e(9);
  const std::int64_t lo = c - 4;
  em().row(3, lo, 9, e.data());
  for (int i = 0; i < 9; ++i) {
    const std::int64_t k = lo + i - (first - 1);
    EXPECT_NEAR(e[static_cast<std::size_t>(i)], std::max(byA[static_cast<std::size_t>(k)], kFloor), 1e-8) << i;
  }
}

TEST_F(EmissionTest, AnAcceptedEdgeSetOverridesTheTrajectory) {
  const rwtacho::effects::DeadTimeFilter filter(0.01, 0.0);
  m.slots.edgeFilter = &filter;
  m.acceptedBefore = {0, 17, 30, 52};
  std::vector<double> e(3);
  em().row(2, 29, 3, e.data());
  EXPECT_EQ(e[0], kFloor);
  EXPECT_EQ(e[1], 1.0);
  EXPECT_EQ(e[2], kFloor);
}

namespace {

/// The edge jitter's row as computed before the band and the table (std::erfc per pulse, the full
/// DP over all 2 span + 2 entries, q from (u - pos) / sig): the reference of the stated bound.
std::vector<double> edgeRowReference(const an::Geometry& g, double ub, double sig, std::int64_t lo, int win,
                                     double floor, int& nPulses) {
  const auto span = static_cast<std::int64_t>(std::ceil(7.0 * sig)) + 2;
  const std::int64_t c = g.index(ub);
  const std::int64_t first = c - span;
  const auto n = static_cast<std::size_t>(2 * span + 1);
  nPulses = static_cast<int>(n);
  std::vector<double> dp(n + 1, 0.0);
  dp[0] = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double q = 0.5 * std::erfc(-((ub - g.pos(first + static_cast<std::int64_t>(i))) / sig) / std::sqrt(2.0));
    for (std::size_t k = i + 1; k-- > 0;) {
      dp[k + 1] += dp[k] * q;
      dp[k] *= (1.0 - q);
    }
  }
  std::vector<double> e(static_cast<std::size_t>(win));
  for (int i = 0; i < win; ++i) {
    const std::int64_t k = lo + i - (first - 1);
    const double p = (k >= 0 && static_cast<std::size_t>(k) <= n) ? dp[static_cast<std::size_t>(k)] : 0.0;
    e[static_cast<std::size_t>(i)] = std::max(p, floor);
  }
  return e;
}

}  // namespace

namespace {

/// The edge jitter's row with q = Phi(z) (FastNormalCdf) for every pulse of the span, except q = 0
/// where z <= -9 (Emission::farQ()), and the band DP over all of them.
std::vector<double> edgeRowEveryPulse(const an::Emission& em, std::size_t b, std::int64_t lo, int win) {
  const double sig = em.spread(b);
  const double ub = (*em.u)[b];
  const auto span = static_cast<std::int64_t>(std::ceil(7.0 * sig)) + 2;
  const std::int64_t first = em.g.index(ub) - span;
  const auto n = static_cast<int>(2 * span + 1);
  std::vector<double> q(static_cast<std::size_t>(n));
  const double invSig = 1.0 / sig;
  for (int i = 0; i < n; ++i) {
    std::int64_t k = (first + i) % em.g.P;
    k += k < 0 ? em.g.P : 0;
    const double pos = static_cast<double>(first + i) + (*em.g.d)[static_cast<std::size_t>(k)];
    q[static_cast<std::size_t>(i)] = (ub - pos) * invSig;
  }
  an::FastNormalCdf::instance().many(q.data(), q.data(), n);
  for (int i = 0; i < n; ++i) {
    const double z = (ub - (static_cast<double>(first + i) +
                            (*em.g.d)[static_cast<std::size_t>(((first + i) % em.g.P + em.g.P) % em.g.P)])) *
                     invSig;
    q[static_cast<std::size_t>(i)] = z <= -9.0 ? 0.0 : q[static_cast<std::size_t>(i)];
  }
  std::vector<double> e(static_cast<std::size_t>(win));
  std::vector<double> scratch;
  const auto kLo = static_cast<int>(lo - (first - 1));
  an::poissonBinomialBand(q.data(), n, kLo, kLo + win - 1, e.data(), scratch);
  for (double& x : e) {
    x = std::max(x, em.floor);
  }
  return e;
}

}  // namespace

// Issue 13: a row spread every pulse of its span, 7 sigma + 2 spacings either side, though the
// pulses more than 9 sigma before u_b have Phi exactly 1 (each a step of the DP that moves the
// distribution up by one) and those more than 9 sigma after it Phi below 1.1e-19; the row now counts
// the first into its offset and takes the second as not passed (q = 0, steps that change nothing).
// Bit for bit the DP over every pulse with those q, over spreads from 0.02 to 3 spacings, nonuniform
// pulses, windows inside and outside the span (the bound against std::erfc: the test below); and at
// the jitter's cold start (0.1 spacings) at most 2.5 pulses a row are spread, not 7.
TEST_F(EmissionTest, EdgeJitterRowSpreadsOnlyThePulsesWithinNineSdBitForBit) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t compared = 0;
  std::size_t differ = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double sig = trial % 2 == 0 ? 0.02 * std::pow(150.0, unit(rng)) : 0.05 + 0.2 * unit(rng);  // spacings
    m.slots.edgeJitterSec = sig / speed[2];
    u[2] = 40.0 + 200.0 * unit(rng);
    const int W = 3 + static_cast<int>(rng() % 18);
    const std::int64_t lo = g.index(u[2]) - W + static_cast<std::int64_t>(rng() % 9) - 4;
    const int win = 2 * W + 1;
    std::vector<double> e(static_cast<std::size_t>(win));
    em().row(2, lo, win, e.data());
    const std::vector<double> want = edgeRowEveryPulse(em(), 2, lo, win);
    for (int i = 0; i < win; ++i) {
      differ += std::memcmp(&e[static_cast<std::size_t>(i)], &want[static_cast<std::size_t>(i)], sizeof(double)) != 0;
      ++compared;
    }
  }
  EXPECT_EQ(differ, 0U) << "of " << compared;
  EXPECT_GT(compared, 200000U);
  m.slots.edgeJitterSec = 0.1 / speed[2];  // the cold start's 0.1 spacings: 7 pulses in the span
  const std::size_t before = an::edgeRowPulsesSpread();
  const int rows = 2000;
  for (int r = 0; r < rows; ++r) {
    u[2] = 40.0 + 200.0 * unit(rng);
    std::vector<double> e(7);
    em().row(2, g.index(u[2]) - 3, 7, e.data());
  }
  const double perRow = static_cast<double>(an::edgeRowPulsesSpread() - before) / rows;
  EXPECT_LE(perRow, 2.5) << "pulses spread a row (the span holds 7)";
}

// Issue 13: the sampling jitter's row (the whole boundary spread) asked std::erfc for both edges of
// every bin; a bin starting 9 sd or more after u_b is now the floor without them (it holds less than
// Phi(-9)), and Phi is 1 without the call at 9 sd or more before. Bit for bit the row of every edge
// (normalCdf per edge, as before), over spreads from 0.02 to 6 spacings, nonuniform pulses, windows
// on either side of u_b, the engine's floors and one below Phi(-9) (where every bin is computed).
TEST_F(EmissionTest, SamplingJitterRowIsTheOneOfEveryEdgeBitForBit) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::size_t compared = 0;
  std::size_t differ = 0;
  for (const double floor : {1e-3, 1e-6, 1e-25}) {
    for (int trial = 0; trial < 6000; ++trial) {
      const double sig = 0.02 * std::pow(300.0, unit(rng));  // spacings
      m.slots.coherentJitterSec = sig / speed[1];
      u[1] = 40.0 + 200.0 * unit(rng);
      const int W = 3 + static_cast<int>(rng() % 18);
      const std::int64_t lo = g.index(u[1]) - W + static_cast<std::int64_t>(rng() % 21) - 10;
      const int win = 2 * W + 1;
      an::Emission em{&m, g, &u, &speed, floor};
      std::vector<double> e(static_cast<std::size_t>(win));
      em.row(1, lo, win, e.data());
      const double s = em.spread(1);
      double prev = an::normalCdf((u[1] - g.pos(lo)) / s);
      for (int i = 0; i < win; ++i) {
        const double next = an::normalCdf((u[1] - g.pos(lo + i + 1)) / s);
        const double want = std::max(prev - next, floor);
        prev = next;
        differ += std::memcmp(&e[static_cast<std::size_t>(i)], &want, sizeof want) != 0;
        ++compared;
      }
    }
  }
  EXPECT_EQ(differ, 0U) << "of " << compared;
  EXPECT_GT(compared, 300000U);
  // at the cold start's 0.1 spacings a row of 7 bins about u_b asks std::erfc for at most 3 of its
  // 8 edges (before: all 8; the counter did not exist)
  m.slots.coherentJitterSec = 0.1 / speed[1];
  const std::size_t before = an::wholeRowEdgesEvaluated();
  const int rows = 2000;
  for (int r = 0; r < rows; ++r) {
    u[1] = 40.0 + 200.0 * unit(rng);
    std::vector<double> e(7);
    em().row(1, g.index(u[1]) - 3, 7, e.data());
  }
  m.slots.coherentJitterSec = 0.0;
  const double perRow = static_cast<double>(an::wholeRowEdgesEvaluated() - before) / rows;
  EXPECT_LE(perRow, 3.0) << "edges a row with std::erfc (a row of 7 bins has 8)";
}

// The bound in docs/analysis.md ("The model"): each probability of the edge jitter's row is within
// n * kEdgeJitterRowError of the computation with std::erfc and the full DP (n pulses spread).
TEST_F(EmissionTest, EdgeJitterRowIsWithinItsStatedBoundOfTheFullComputation) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worstPerPulse = 0.0;
  int compared = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double sig = 0.02 + 2.6 * unit(rng);  // pulse spacings
    m.slots.edgeJitterSec = sig / speed[2];
    u[2] = 40.0 + 200.0 * unit(rng);
    const int W = 3 + static_cast<int>(rng() % 6);
    const std::int64_t lo = g.index(u[2]) - W + static_cast<std::int64_t>(rng() % 5) - 2;
    const int win = 2 * W + 1;
    std::vector<double> e(static_cast<std::size_t>(win));
    em().row(2, lo, win, e.data());
    int n = 0;
    const std::vector<double> ref = edgeRowReference(g, u[2], sig, lo, win, kFloor, n);
    for (int i = 0; i < win; ++i) {
      const double d = std::fabs(e[static_cast<std::size_t>(i)] - ref[static_cast<std::size_t>(i)]);
      ASSERT_LE(d, n * an::kEdgeJitterRowError) << "sig " << sig << " u " << u[2] << " i " << i;
      worstPerPulse = std::max(worstPerPulse, d / n);
      ++compared;
    }
  }
  EXPECT_GT(compared, 20000);
  std::printf("edge jitter row: largest |difference| / pulses = %.3g (bound %.3g)\n", worstPerPulse,
              an::kEdgeJitterRowError);
}

// runForward()'s early stop reads maxProbability(): with each pulse spread on its own it must bound
// every probability of the row (or the early stop could end a pass that would have won), and say
// something (below 1) once the spread covers a spacing.
TEST_F(EmissionTest, EdgeJitterMaxProbabilityBoundsEveryProbabilityOfTheRow) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double widest = 0.0;
  for (int k = 0; k < kP; ++k) {
    widest = std::max(widest, g.pos(k + 1) - g.pos(k));
  }
  double tightest = 1.0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double sig = 0.01 + 2.6 * unit(rng);
    m.slots.edgeJitterSec = sig / speed[2];
    u[2] = 40.0 + 200.0 * unit(rng);
    const std::int64_t lo = g.index(u[2]) - 6;
    std::vector<double> e(13);
    em().row(2, lo, 13, e.data());
    const double bound = em().maxProbability(2, widest);
    for (int i = 0; i < 13; ++i) {
      ASSERT_LE(e[static_cast<std::size_t>(i)], bound) << "sig " << sig << " u " << u[2] << " i " << i;
    }
    if (sig > 1.0) {
      tightest = std::min(tightest, bound);
      EXPECT_LT(bound, 0.75) << "sig " << sig;
    }
  }
  EXPECT_LT(tightest, 0.5);
}

// Issue 13: the structure fit's Viterbi pass and the forward pass after it, at one trajectory,
// asked every boundary for the same edge-jitter row (only the floor differs); the rows kept by
// EdgeRowCache must be the rows computed, bit for bit, for any window inside the one kept and any
// floor, and a row of another trajectory, boundary position or spread is never read.
TEST_F(EmissionTest, EdgeJitterRowsKeptForATrajectoryAreTheRowsComputedBitForBit) {
  m.slots.edgeJitterSec = 0.004;  // 1.6 spacings: 2 * (ceil(7 * 1.6) + 2) + 1 = 29 pulses a row
  auto computedAt = [&](std::size_t b, std::int64_t lo, int win) {
    std::vector<double> e(static_cast<std::size_t>(win));
    em().row(b, lo, win, e.data());  // floor kFloor
    return e;
  };
  an::EdgeRowCache rows;
  rows.newTrajectory();
  an::Emission kept = em();
  kept.rows = &rows;
  kept.floor = 1e-3;  // the Viterbi pass's floor; the forward pass below asks with kFloor
  std::size_t hits = 0;
  for (std::size_t b = 0; b < u.size(); ++b) {
    const std::int64_t lo = g.index(u[b]) - 3;
    std::vector<double> first(7);
    kept.floor = 1e-3;
    kept.row(b, lo, 7, first.data());  // computed and kept
    EXPECT_EQ(rows.hits(), hits);
    std::vector<double> fresh(7);
    an::Emission plain = em();
    plain.floor = 1e-3;
    plain.row(b, lo, 7, fresh.data());
    EXPECT_EQ(first, fresh) << b;
    // inside the kept window, with another floor: read, and equal to the computation
    kept.floor = kFloor;
    for (const auto& [from, win] : {std::pair<int, int>{0, 7}, {1, 5}, {2, 3}, {6, 1}}) {
      std::vector<double> read(static_cast<std::size_t>(win));
      std::vector<double> computed(static_cast<std::size_t>(win));
      kept.row(b, lo + from, win, read.data());
      EXPECT_EQ(rows.hits(), ++hits) << b << " " << from;
      em().row(b, lo + from, win, computed.data());
      EXPECT_EQ(read, computed) << b << " " << from;
    }
    // a window reaching outside the kept one is computed (and not kept: wider than the first)
    std::vector<double> wider(9);
    std::vector<double> widerComputed(9);
    kept.row(b, lo - 1, 9, wider.data());
    EXPECT_EQ(rows.hits(), hits);
    em().row(b, lo - 1, 9, widerComputed.data());
    EXPECT_EQ(wider, widerComputed);
    kept.row(b, lo, 7, first.data());  // the first row is still kept
    EXPECT_EQ(rows.hits(), ++hits);
    EXPECT_EQ(first, computedAt(b, lo, 7));
    // the memory: the window's 7 values per boundary (a million boundaries: 56 MB of values)
    EXPECT_EQ(rows.valuesPerBoundary(), 7U);
  }
  // another position of the boundary, another spread, another trajectory: not read
  std::vector<double> e(7);
  const std::int64_t lo3 = g.index(u[3]) - 3;
  u[3] += 1e-12;
  kept.row(3, lo3, 7, e.data());
  EXPECT_EQ(rows.hits(), hits);
  speed[3] *= 1.0 + 1e-12;
  kept.row(3, lo3, 7, e.data());
  EXPECT_EQ(rows.hits(), hits);
  kept.row(3, lo3, 7, e.data());
  EXPECT_EQ(rows.hits(), ++hits);  // the same again: read
  rows.newTrajectory();
  kept.row(3, lo3, 7, e.data());
  EXPECT_EQ(rows.hits(), hits);
  std::vector<double> computed(7);
  em().row(3, lo3, 7, computed.data());
  EXPECT_EQ(e, computed);
}
