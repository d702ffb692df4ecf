// The debounce's dead-time walk (DeadTimeFilter::accept, src/effects/debounce.cpp) goes from one
// accepted pulse to the next instead of timing every pulse (issue 13: at 6000 rpm, P 36, a sample
// holds 360 pulses, and the diagnosis without ref_rpm walks the trajectory thousands of times).
// Against the walk that times every pulse in turn, written out here: the same accepted pulses, the
// same counts per boundary, on trajectories whose speed changes from sample to sample, with and
// without pulse offsets; and the pulses timed grow with the accepted ones, not with the pulses.
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <vector>

#include "debounce.hpp"

namespace fx = rwtacho::effects;

namespace {

struct Walked {
  std::vector<std::int64_t> accepted, before;
  std::int64_t base = 0;
};

/// Every pulse in turn along the piecewise-linear trajectory (no gaps), as the filter did before.
Walked everyPulse(const fx::EdgeFilterContext& c, double tau, double lead) {
  const fx::PulseGeometry& g = c.pulses;
  Walked w;
  w.before.assign(c.boundaries, 0);
  double lastT = c.tSec[0] - std::max(0.0, lead);
  std::int64_t j = g.index(c.u[0]) + 1;
  std::int64_t n = g.index(c.u[0]) + 1;
  w.base = n;
  for (std::size_t b = 0; b < c.boundaries; ++b) {
    if (b > 0) {
      const double u0 = c.u[b - 1], u1 = c.u[b], t0 = c.tSec[b - 1], t1 = c.tSec[b];
      for (; u1 > u0 && g.pos(j) <= u1; ++j) {
        const double te = t0 + (g.pos(j) - u0) / (u1 - u0) * (t1 - t0);
        if (te - lastT >= tau) {
          lastT = te;
          w.accepted.push_back(j);
          ++n;
        }
      }
    }
    w.before[b] = n - 1;
  }
  return w;
}

struct Log {
  std::vector<double> t, u;
  std::vector<char> start;
};

/// N samples of Ts = 0.1 s at `perSample` pulses per sample, the speed off by up to `wobble`
/// (relative) from sample to sample.
Log trajectory(std::size_t n, double perSample, double wobble, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> w(-wobble, wobble);
  Log l;
  double u = 0.37;
  for (std::size_t b = 0; b <= n; ++b) {
    l.t.push_back(0.1 * static_cast<double>(b));
    l.u.push_back(u);
    l.start.push_back(b == 0 ? 1 : 0);
    u += perSample * (1.0 + w(rng));
  }
  return l;
}

}  // namespace

TEST(DebounceJump, AcceptsThePulsesTheWalkOverEveryPulseAccepts) {
  const std::vector<std::vector<double>> offsetSets = {std::vector<double>(36, 0.0),
                                                       {0.12, -0.2, 0.05, 0.31, -0.08, 0.0, 0.2, -0.4, 0.0}};
  std::size_t cases = 0;
  for (const auto& offsets : offsetSets) {
    const int P = static_cast<int>(offsets.size());
    for (double perSample : {7.3, 90.0, 360.0}) {
      const Log l = trajectory(200, perSample, 0.05, 3);
      const fx::EdgeFilterContext c{l.t.size(), l.t.data(), l.u.data(), l.start.data(), fx::PulseGeometry{&offsets, P}};
      const double spacingSec = 0.1 / perSample;
      // dead times below, at and above whole spacings (where rounding decides a tie), and leads
      for (double k : {0.3, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.7, 6.0, 11.0}) {
        for (double leadFraction : {0.1, 0.5, 0.9}) {
          SCOPED_TRACE(::testing::Message() << "P " << P << ", " << perSample << " per sample, tau " << k
                                            << " spacings, lead " << leadFraction);
          const double tau = k * spacingSec;
          const fx::DeadTimeFilter f(tau, leadFraction * tau);
          std::vector<std::int64_t> accepted, before;
          std::int64_t base = -1;
          ASSERT_TRUE(f.accept(c, accepted, before, base));
          const Walked w = everyPulse(c, tau, leadFraction * tau);
          EXPECT_EQ(base, w.base);
          EXPECT_EQ(accepted, w.accepted);
          EXPECT_EQ(before, w.before);
          // a score's walk (countsOnly): the same counts per boundary, no pulses listed
          fx::EdgeFilterContext score = c;
          score.countsOnly = true;
          std::vector<std::int64_t> none, countsOnly;
          std::int64_t scoreBase = -1;
          ASSERT_TRUE(f.accept(score, none, countsOnly, scoreBase));
          EXPECT_EQ(scoreBase, w.base);
          EXPECT_EQ(countsOnly, w.before);
          EXPECT_TRUE(none.empty());
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 2U * 3U * 10U * 3U);
}

TEST(DebounceJump, ThePulsesTimedGrowWithTheAcceptedOnesNotWithThePulses) {
  // 360 pulses per sample (6000 rpm, P 36) and a dead time of 2.5 spacings: every third pulse
  // passes. The walk over every pulse timed all 72 000 pulses; the jump times about two per
  // accepted pulse (the estimate and its neighbour), and fewer with evenly spaced pulses
  const std::vector<double> offsets(36, 0.0);
  const Log l = trajectory(200, 360.0, 0.02, 5);
  const fx::EdgeFilterContext c{l.t.size(), l.t.data(), l.u.data(), l.start.data(), fx::PulseGeometry{&offsets, 36}};
  const double tau = 2.5 * 0.1 / 360.0;
  const fx::DeadTimeFilter f(tau, 0.5 * tau);
  std::vector<std::int64_t> accepted, before;
  std::int64_t base = 0;
  ASSERT_TRUE(f.accept(c, accepted, before, base));
  const double pulses = l.u.back() - l.u.front();
  EXPECT_NEAR(static_cast<double>(accepted.size()), pulses / 3.0, 0.02 * pulses);
  // evenly spaced pulses: the accepted ones of a sample are a progression after the first, so a
  // few pulses are timed per sample, not per accepted pulse
  EXPECT_LE(f.timed(), 8U * 200U);
  // with offsets, about two per accepted pulse
  const std::vector<double> offs = {0.1, -0.1, 0.05, -0.05, 0.0, 0.0};
  const fx::EdgeFilterContext c2{l.t.size(), l.t.data(), l.u.data(), l.start.data(), fx::PulseGeometry{&offs, 6}};
  ASSERT_TRUE(f.accept(c2, accepted, before, base));
  EXPECT_LE(f.timed(), 2 * accepted.size() + 2 * 200);
  EXPECT_LT(static_cast<double>(f.timed()), 0.75 * pulses);
}

TEST(DebounceJump, AScoreCountsTheAcceptedPulsesWithoutListingThem) {
  // Without ref_rpm the diagnosis scores thousands of trajectories per debounce fit, and each
  // score listed every accepted pulse (360 per sample at 6000 rpm, P 36, under one spacing of
  // dead time) though the forward pass reads only the counts per boundary. The old filter had no
  // way to skip the list (EdgeFilterContext::countsOnly did not exist: 72 000 entries here).
  const std::vector<double> offsets(36, 0.0);
  const Log l = trajectory(200, 360.0, 0.02, 7);
  fx::EdgeFilterContext c{l.t.size(), l.t.data(), l.u.data(), l.start.data(), fx::PulseGeometry{&offsets, 36}};
  for (double k : {0.5, 1.5, 2.5, 5.5}) {
    SCOPED_TRACE(::testing::Message() << "tau " << k << " spacings");
    const double tau = k * 0.1 / 360.0;
    const fx::DeadTimeFilter f(tau, 0.5 * tau);
    c.countsOnly = false;
    std::vector<std::int64_t> listed, before;
    std::int64_t base = 0;
    ASSERT_TRUE(f.accept(c, listed, before, base));
    ASSERT_GT(listed.size(), 200U * 360U / (static_cast<std::size_t>(k) + 2U));
    c.countsOnly = true;
    std::vector<std::int64_t> none, counted;
    std::int64_t countedBase = 0;
    ASSERT_TRUE(f.accept(c, none, counted, countedBase));
    EXPECT_TRUE(none.empty());
    EXPECT_EQ(counted, before);
    EXPECT_EQ(countedBase, base);
    // the counts: the listed pulses up to each boundary
    EXPECT_EQ(counted.back() + 1 - base, static_cast<std::int64_t>(listed.size()));
  }
}

TEST(DebounceJump, AWalkWhoseSpeedStaysInOneClassTimesOnlyTheFirstPulses) {
  // Without ref_rpm every score of the debounce's cold starts walks a straight line, on which the
  // accepted pulses after the first are every m-th (m = ceil(dead time / spacing), the same in
  // every sample when the spacing stays clear of the dead time's class bounds): the walk then needs
  // to time only the pulses up to the first accepted one, not a few in every sample (issue 13).
  // 200 samples at 360 pulses a sample (6000 rpm, P 36), the speed within 2 % from sample to sample
  // and straight, a dead time of 2.5 spacings (every third pulse) and of 0.5 (every pulse).
  const std::vector<double> offsets(36, 0.0);
  for (double wobble : {0.0, 0.02}) {
    const Log l = trajectory(200, 360.0, wobble, 11);
    fx::EdgeFilterContext c{l.t.size(), l.t.data(), l.u.data(), l.start.data(), fx::PulseGeometry{&offsets, 36}};
    for (double k : {0.5, 2.5, 5.5}) {
      for (bool countsOnly : {false, true}) {
        SCOPED_TRACE(::testing::Message()
                     << "wobble " << wobble << ", tau " << k << " spacings, countsOnly " << countsOnly);
        const double tau = k * 0.1 / 360.0;
        const fx::DeadTimeFilter f(tau, 0.5 * tau);
        c.countsOnly = countsOnly;
        std::vector<std::int64_t> accepted, before;
        std::int64_t base = -1;
        ASSERT_TRUE(f.accept(c, accepted, before, base));
        const Walked w = everyPulse(c, tau, 0.5 * tau);
        EXPECT_EQ(base, w.base);
        EXPECT_EQ(before, w.before);
        if (!countsOnly) {
          EXPECT_EQ(accepted, w.accepted);
        }
        // the pulses up to the first accepted one (within the dead time and the lead: a few
        // spacings), not a few per sample (the jump timed 2 to 8 in each of the 200)
        EXPECT_LE(f.timed(), 16U);
      }
    }
  }
}
