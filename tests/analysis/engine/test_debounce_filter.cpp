// The debounce model (the DeadTimeFilter of src/effects/debounce.cpp, through the engine's edge
// filter slot, src/analysis/accepted_edges.cpp): which pulses an input filter with a dead time
// accepts along a trajectory, against a direct walk over the pulse times.
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "debounce.hpp"
#include "engine_fixture.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

constexpr int kP = 6;
constexpr std::size_t kN = 40;
constexpr double kU0 = 0.37;     // spacings at t = 0
constexpr double kRate = 100.0;  // spacings per second: about 10 ms between pulses

struct Debounce : ::testing::Test {
  std::vector<double> offsets{0.12, -0.2, 0.05, 0.31, -0.08, 0.0};
  an::Geometry g{&offsets, kP};
  std::vector<double> u;
  an::Engine::Impl m = an::test::makeImpl(kP, 0.1, kN);
  fx::DeadTimeFilter filter;
  void SetUp() override {
    for (std::size_t b = 0; b <= kN; ++b) {
      u.push_back(kU0 + kRate * m.tB[b]);
    }
  }
  /// The filter walked pulse by pulse in time: accepted pulse indices, and per boundary the
  /// number accepted so far (every pulse before the log counted as accepted) minus one.
  void direct(double tau, double lead, std::vector<std::int64_t>& accepted, std::vector<std::int64_t>& before) const {
    const std::int64_t first = g.index(u[0]) + 1;
    double last = m.tB[0] - lead;
    std::int64_t n = first;
    accepted.clear();
    before.assign(kN + 1, 0);
    std::size_t b = 0;
    for (std::int64_t j = first; g.pos(j) <= u[kN]; ++j) {
      for (; b <= kN && u[b] < g.pos(j); ++b) {
        before[b] = n - 1;
      }
      const double te = (g.pos(j) - kU0) / kRate;
      if (te - last >= tau) {
        last = te;
        accepted.push_back(j);
        ++n;
      }
    }
    for (; b <= kN; ++b) {
      before[b] = n - 1;
    }
  }
  void check(double tau, double lead) {
    filter = fx::DeadTimeFilter(tau, lead);
    m.slots.edgeFilter = &filter;
    an::acceptEdges(m, g, u);
    std::vector<std::int64_t> accepted;
    std::vector<std::int64_t> before;
    direct(tau, lead, accepted, before);
    EXPECT_EQ(m.accepted, accepted) << "tau " << tau;
    EXPECT_EQ(m.acceptedBefore, before) << "tau " << tau;
    EXPECT_EQ(m.acceptedBase, g.index(u[0]) + 1);
  }
};

}  // namespace

TEST_F(Debounce, ShortDeadTimeAcceptsEveryPulse) {
  check(0.003, 0.0);  // below the closest pair (6.1 ms): the fast path
  std::int64_t pulses = g.index(u[kN]) - g.index(u[0]);
  EXPECT_EQ(static_cast<std::int64_t>(m.accepted.size()), pulses);
}

TEST_F(Debounce, DeadTimeBetweenPulseSpacingsDropsTheCloseOnes) {
  check(0.0075, 0.0);
  EXPECT_LT(m.accepted.size(), static_cast<std::size_t>(g.index(u[kN]) - g.index(u[0])));
  EXPECT_GT(m.accepted.size(), 0U);
}

TEST_F(Debounce, LongDeadTimeAndTheLeadBeforeTheLog) {
  check(0.025, 0.0);
  const auto late = m.accepted;
  check(0.025, 0.02);  // the last accepted edge 20 ms before the log: the first pulse passes
  EXPECT_NE(m.accepted, late);
}

TEST_F(Debounce, NoFilterOrABrokenTrajectoryGivesNoModel) {
  m.slots.edgeFilter = nullptr;
  an::acceptEdges(m, g, u);
  EXPECT_TRUE(m.acceptedBefore.empty());
  filter = fx::DeadTimeFilter(0.01, 0.0);
  m.slots.edgeFilter = &filter;
  u[20] = 1e8;  // a diverged fit: not walked
  an::acceptEdges(m, g, u);
  EXPECT_TRUE(m.acceptedBefore.empty());
  EXPECT_TRUE(m.accepted.empty());
}

TEST(DebounceAcrossAGap, TheFilterKeepsRunningWhileSamplesAreLost) {
  // samples at 0.1 s .. 4.0 s with 1.5 .. 1.9 s lost: the engine's layout puts a segment start at
  // 1.9 s (the first sample after the gap, less Ts); the filter on the wheel never stopped, so the
  // pulses it accepts are those of one walk in time over the whole log, gap included
  std::vector<double> offsets{0.12, -0.2, 0.05, 0.31, -0.08, 0.0};
  const an::Geometry g{&offsets, kP};
  an::Engine::Impl m = an::test::makeImpl(kP, 0.1, 35);
  m.tB.clear();
  m.isReset.clear();
  m.sampleEnd.clear();
  m.tB.push_back(0.0);
  m.isReset.push_back(1);
  for (int k = 1; k <= 40; ++k) {
    if (k >= 15 && k < 20) {
      continue;
    }
    if (k == 20) {
      m.tB.push_back(1.9);
      m.isReset.push_back(1);
    }
    m.tB.push_back(0.1 * k);
    m.isReset.push_back(0);
    m.sampleEnd.push_back(m.tB.size() - 1);
  }
  m.nBoundaries = m.tB.size();
  ASSERT_EQ(m.sampleEnd.size(), m.nSamples);
  std::vector<double> u;
  for (double t : m.tB) {
    u.push_back(kU0 + kRate * t);
  }
  for (double tau : {0.0075, 0.025}) {
    const fx::DeadTimeFilter filter(tau, 0.0);
    m.slots.edgeFilter = &filter;
    an::acceptEdges(m, g, u);
    // the direct walk: every pulse from the first after u_0, accepted when tau after the last
    std::vector<std::int64_t> accepted;
    std::vector<std::int64_t> before(m.nBoundaries, 0);
    const std::int64_t first = g.index(u[0]) + 1;
    std::int64_t n = first;
    double last = m.tB[0];  // the last accepted edge at the log start (no lead)
    std::size_t b = 0;
    for (std::int64_t j = first; g.pos(j) <= u.back(); ++j) {
      for (; b < m.nBoundaries && u[b] < g.pos(j); ++b) {
        before[b] = n - 1;
      }
      const double te = (g.pos(j) - kU0) / kRate;
      if (te - last >= tau) {
        last = te;
        accepted.push_back(j);
        ++n;
      }
    }
    for (; b < m.nBoundaries; ++b) {
      before[b] = n - 1;
    }
    EXPECT_EQ(m.accepted, accepted) << "tau " << tau;
    EXPECT_EQ(m.acceptedBefore, before) << "tau " << tau;
  }
}
