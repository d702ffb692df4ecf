// The counter model (the WrappingCounter of src/effects/counter_width.cpp, through the engine's
// counter slot, src/analysis/counter_unwrap.cpp): counts logged modulo 2^bits unwrapped against
// the trajectory, the reference speed, or the previous count.
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "counter_width.hpp"
#include "engine_fixture.hpp"

namespace an = rwtacho::analysis;

namespace {

struct Unwrap : ::testing::Test {
  static constexpr int kP = 18;
  static constexpr std::size_t kN = 50;
  std::vector<double> offsets = std::vector<double>(kP, 0.0);
  an::Geometry g{&offsets, kP};
  std::vector<double> u;
  std::vector<std::int64_t> truth;
  an::Observations obs;
  an::Engine::Impl m = an::test::makeImpl(kP, 0.1, kN);
  rwtacho::effects::WrappingCounter counter;
  void SetUp() override {
    for (int k = 0; k < kP; ++k) {
      offsets[static_cast<std::size_t>(k)] = 0.03 * std::sin(1.7 * k);
    }
    // 150 spacings per second with a slow wobble: 13 to 17 pulses per sample
    for (std::size_t b = 0; b <= kN; ++b) {
      const double t = m.tB[b];
      u.push_back(0.41 + 150.0 * t + 3.0 * std::sin(0.9 * t));
    }
    obs.pulsesPerRev = kP;
    obs.tsSec = 0.1;
    for (std::size_t n = 0; n < kN; ++n) {
      truth.push_back(g.index(u[n + 1]) - g.index(u[n]));
      obs.t.push_back(m.tB[n + 1]);
    }
  }
  void logModulo(int bits) {
    obs.counts.clear();
    for (auto c : truth) {
      obs.counts.push_back(c % (std::int64_t{1} << bits));
    }
    counter = rwtacho::effects::WrappingCounter(bits);
    m.slots.counter = &counter;
  }
};

}  // namespace

TEST_F(Unwrap, AgainstTheTrajectoryRestoresEveryCount) {
  logModulo(4);
  an::unwrapCounts(m, obs, g, u, true);
  EXPECT_EQ(m.countsEff, truth);
  ASSERT_NE(obs.counts, truth);  // the log did wrap
}

TEST_F(Unwrap, AgainstTheReferenceWithoutATrajectory) {
  logModulo(4);
  obs.refRpm.assign(kN, 150.0 * 60.0 / kP);  // 15 pulses per sample
  m.hasRef = true;
  an::unwrapCounts(m, obs, g, u, false);
  EXPECT_EQ(m.countsEff, truth);  // every true count within 8 of 15
}

TEST_F(Unwrap, WithNeitherItFollowsThePreviousCount) {
  obs.counts = {5, 6, 7, 0, 1, 7};  // 5, 6, 7, 8, 9, 7 through a 3-bit counter
  m = an::test::makeImpl(kP, 0.1, obs.counts.size());
  counter = rwtacho::effects::WrappingCounter(3);
  m.slots.counter = &counter;
  an::unwrapCounts(m, obs, g, u, false);
  EXPECT_EQ(m.countsEff, (std::vector<std::int64_t>{5, 6, 7, 8, 9, 7}));
}

TEST_F(Unwrap, NoCounterModelLeavesTheCounts) {
  logModulo(4);
  m.slots.counter = nullptr;
  an::unwrapCounts(m, obs, g, u, true);
  EXPECT_EQ(m.countsEff, obs.counts);
}

TEST(WrappingCounter, WrapsAndUnwrapsByHand) {
  const rwtacho::effects::WrappingCounter c(4);  // modulo 16
  EXPECT_EQ(c.unwrap(3, 19.0), 19);              // 3 + 16
  EXPECT_EQ(c.unwrap(3, 26.0), 19);              // (26 - 3) / 16 = 1.44: one wrap
  EXPECT_EQ(c.unwrap(3, 28.0), 35);              // 1.56: two
  EXPECT_EQ(c.unwrap(12, 2.0), 12);              // never below what was logged
  EXPECT_DOUBLE_EQ(c.wrap(37.5), 5.5);
  EXPECT_DOUBLE_EQ(c.wrap(15.0), 15.0);
}
