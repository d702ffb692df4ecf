// The engine's slip tables (src/analysis/slip_tables.cpp): each channel's pmf convolved, the
// unexplained-slip floor added, cached by count; the transition row of a logged count; the sizes
// of the tables and of the window of states.
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "engine_fixture.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

/// Loses one pulse with probability a = min(0.4, 0.02 m) (m true pulses), else none.
class LoseOne final : public fx::SlipChannel {
 public:
  static double prob(std::int64_t m) { return std::min(0.4, 0.02 * static_cast<double>(m)); }
  void deltaPmf(std::int64_t m, double /*ts*/, int h, double* pmf) const override {
    pmf[h] = 1.0 - prob(m);
    pmf[h + 1] = prob(m);
  }
  double deltaSpread(std::int64_t /*m*/, double /*ts*/) const override { return 1.0; }
};

/// Adds one pulse with probability 0.1.
class AddOne final : public fx::SlipChannel {
 public:
  void deltaPmf(std::int64_t /*m*/, double /*ts*/, int h, double* pmf) const override {
    pmf[h] = 0.9;
    pmf[h - 1] = 0.1;
  }
  double deltaSpread(std::int64_t /*m*/, double /*ts*/) const override { return 1.0; }
};

constexpr double kFloor = 1e-6;

/// The expected floored pmf of both channels for m true pulses, delta = -3..3 (outside: 0).
double expected(std::int64_t m, int delta) {
  const double a = LoseOne::prob(m);
  const double b = 0.1;
  double p = 0.0;
  if (delta == -1) {
    p = (1.0 - a) * b;
  } else if (delta == 0) {
    p = (1.0 - a) * (1.0 - b);
  } else if (delta == 1) {
    p = a * (1.0 - b);
  }
  p += delta == 0 ? a * b : 0.0;  // one lost and one added
  const double keep = 1.0 - kFloor * 2.0 * an::kBaseHalfWidth;
  return keep * p + ((delta != 0 && std::abs(delta) <= an::kBaseHalfWidth) ? kFloor : 0.0);
}

struct Tables : ::testing::Test {
  LoseOne lose;
  AddOne add;
  an::Engine::Impl m = an::test::makeImpl(18, 0.1, 4, {3, 7, 0, 12});
  void SetUp() override {
    m.slots.slips = {&lose, &add};
    an::prepareSlips(m);
  }
};

}  // namespace

TEST_F(Tables, PmfIsTheChannelsConvolutionPlusTheFloor) {
  const int h = m.deltaHalf;
  for (std::int64_t c : {0, 5, 19, 40}) {
    const double* pmf = an::slipPmf(m, c, kFloor);
    double sum = 0.0;
    for (int d = -h; d <= h; ++d) {
      EXPECT_NEAR(pmf[d + h], expected(c, d), 1e-15) << "m " << c << " delta " << d;
      sum += pmf[d + h];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST_F(Tables, ACachedRowIsTheSameRow) {
  const double* first = an::slipPmf(m, 5, kFloor);
  const double v = first[m.deltaHalf + 1];
  (void)an::slipPmf(m, 30, kFloor);  // grows the cache
  const double* again = an::slipPmf(m, 5, kFloor);
  EXPECT_EQ(again[m.deltaHalf + 1], v);
  EXPECT_NEAR(v, expected(5, 1), 1e-15);
}

TEST_F(Tables, TransitionRowOfALoggedCountReadsEachTrueCountsTable) {
  const int h = m.deltaHalf;
  std::vector<double> scratch(static_cast<std::size_t>(2 * h + 1));
  for (std::int64_t c : {1, 12}) {
    const double* t = an::transitions(m, c, false, nullptr, kFloor, scratch);
    for (int d = -h; d <= h; ++d) {
      // P(delta | c + delta true pulses): the count logged is c
      const double want = c + d < 0 ? 0.0 : expected(c + d, d);
      EXPECT_NEAR(t[d + h], want, 1e-15) << "c " << c << " delta " << d;
    }
  }
}

TEST_F(Tables, ExpectedSlipsAreTheTablesMeans) {
  for (std::int64_t c : {2, 10}) {
    double mean = 0.0;
    for (int d = -3; d <= 3; ++d) {
      mean += d * expected(c, d);
    }
    EXPECT_NEAR(an::expectedDelta(m, c, kFloor), mean, 1e-14);
    // the channels' own |delta| without the floor: a lost one plus an added one
    EXPECT_NEAR(an::expectedAbsSlip(m, c), LoseOne::prob(c) + 0.1, 1e-14);
  }
}

TEST_F(Tables, TablesSpanTheChannelsSpreadAndTheWindowItsDeviation) {
  // H = 3 + ceil(5 * (1 + 1)); the window: 3 + 1 + ceil(5 sd) with sd < 1 here, so at most 9
  EXPECT_EQ(m.deltaHalf, an::kBaseHalfWidth + 10);
  EXPECT_LE(m.stateHalf, an::kBaseHalfWidth + 1 + 5);
  EXPECT_GE(m.stateHalf, an::kBaseHalfWidth + 1);
  m.fullSlipWindow = true;
  an::prepareSlips(m);
  EXPECT_EQ(m.stateHalf, m.deltaHalf);
  m.slots.slips.clear();
  an::prepareSlips(m);
  EXPECT_EQ(m.deltaHalf, an::kBaseHalfWidth);
  EXPECT_EQ(an::expectedDelta(m, 7, kFloor), 0.0);
  // without channels one row serves every count: only the floor
  const double* pmf = an::slipPmf(m, 9, kFloor);
  EXPECT_NEAR(pmf[an::kBaseHalfWidth], 1.0 - 6.0 * kFloor, 1e-15);
  EXPECT_EQ(pmf[an::kBaseHalfWidth + 1], kFloor);
}
