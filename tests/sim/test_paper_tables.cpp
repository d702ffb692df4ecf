// The paper's worked tables (Son 2021), reproduced by the simulator with only the nonuniformity
// effect, through both counting paths. Expected values are the paper's, not the code's.
#include <gtest/gtest.h>
#include <vector>

#include "sim_test_support.hpp"

namespace rwtacho {
namespace {

using simtest::kRpm100Over3;
using simtest::kRpm50Over3;

constexpr int kP = 18;
constexpr double kTs = 0.1;

/// Counts through the fast path, after checking that the edge path gives the same.
std::vector<std::int64_t> countsBothPaths(const sim::SimRequest& r) {
  const sim::SimResult fast = simtest::run(r);
  EXPECT_TRUE(fast.fastPath);
  const sim::SimResult edge = simtest::runEdgePath(r);
  EXPECT_EQ(fast.counts, edge.counts) << "fast and edge paths disagree";
  return fast.counts;
}

// Table 2: 50 rpm turns 30 deg per sample (N1 = 0, N2 = 1, phi_rem = 10 deg): counts 1,2,1,2
// and w_M = 60 mcnt / (P Ts) = 33.333, 66.666 rpm.
TEST(SimPaperTable2, FiftyRpmCountsOneTwoOneTwo) {
  const auto counts = countsBothPaths(simtest::request(kP, kTs, 50.0, 4));
  EXPECT_EQ(counts, (std::vector<std::int64_t>{1, 2, 1, 2}));
  const double expectedRpm[] = {100.0 / 3.0, 200.0 / 3.0, 100.0 / 3.0, 200.0 / 3.0};
  for (std::size_t n = 0; n < counts.size(); ++n) {
    EXPECT_NEAR(60.0 * static_cast<double>(counts[n]) / (kP * kTs), expectedRpm[n], 1e-9) << "n=" << n + 1;
  }
}

TEST(SimPaperTable2, RefRpmIsTheTrueSpeed) {
  const sim::SimResult res = simtest::run(simtest::request(kP, kTs, 50.0, 4));
  for (double w : res.refRpm) {
    EXPECT_DOUBLE_EQ(w, 50.0);
  }
  ASSERT_EQ(res.tNominal.size(), 4U);
  for (std::size_t n = 0; n < 4; ++n) {
    EXPECT_DOUBLE_EQ(res.tNominal[n], static_cast<double>(n + 1) * kTs);  // nominal n*Ts
  }
}

// Table 3: the fraction of samples with mcnt = 2 is phi_rem / (360/P) (eq 8). Over 20 samples
// (one full cycle of phi_rem at 1 deg steps) and over 200 it is exactly the paper's fraction.
struct Table3Row {
  double rpm;
  int twosPer20;
};

TEST(SimPaperTable3, FractionOfTwoCountsMatchesPhiRem) {
  const Table3Row rows[] = {{kRpm100Over3, 0}, {35.0, 1}, {50.0, 10}, {65.0, 19}, {200.0 / 3.0, 20}};
  for (const Table3Row& row : rows) {
    for (std::size_t samples : {std::size_t{20}, std::size_t{200}}) {
      const auto counts = countsBothPaths(simtest::request(kP, kTs, row.rpm, samples));
      int ones = 0;
      int twos = 0;
      for (auto c : counts) {
        ones += c == 1 ? 1 : 0;
        twos += c == 2 ? 1 : 0;
      }
      EXPECT_EQ(ones + twos, static_cast<int>(samples)) << row.rpm << " rpm: counts outside 1..2";
      EXPECT_EQ(twos * 20, row.twosPer20 * static_cast<int>(samples)) << row.rpm << " rpm, " << samples << " samples";
    }
  }
}

// Table 7 (Example 4): 33.33 rpm from phi(n-1) = 0.5 deg to phi(n) = 20.5 deg, the pulse at 0 deg
// moved by -1/0/+1 deg (rows) and the pulse at 20 deg moved by -1/0/+1 deg (columns).
TEST(SimPaperTable7, CountForEachPlacementOfTheTwoBoundaryPulses) {
  const int expected[3][3] = {{1, 1, 0}, {1, 1, 0}, {2, 2, 1}};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      std::vector<double> offsets(kP, 0.0);
      offsets[0] = row - 1.0;
      offsets[1] = col - 1.0;
      sim::SimRequest r = simtest::request(kP, kTs, kRpm100Over3, 1, 0.5);
      simtest::addEffect(r, "nonuniformity", {{"offsets", simtest::joinList(offsets)}});
      const auto counts = countsBothPaths(r);
      ASSERT_EQ(counts.size(), 1U);
      EXPECT_EQ(counts[0], expected[row][col]) << "pulse 0 at " << row - 1 << " deg, pulse 1 at " << 19 + col << " deg";
    }
  }
}

// Example 7 / Table 10: pulses at 1, 19, 41, 59, 81, ... (alternately +1 and -1 deg).
sim::SimRequest example7(double rpm, std::size_t samples, bool nonuniform) {
  sim::SimRequest r = simtest::request(kP, kTs, rpm, samples);
  if (nonuniform) {
    simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}, {"pattern", "alternating"}});
  }
  return r;
}

TEST(SimPaperTable10, AlternatingPatternPlacesPulsesAtOneNineteenFortyOne) {
  const sim::SimResult res = simtest::run(example7(kRpm100Over3, 1, true));
  ASSERT_EQ(res.offsetsDeg.size(), 18U);
  for (std::size_t k = 0; k < 18; ++k) {
    EXPECT_DOUBLE_EQ(res.offsetsDeg[k], k % 2 == 0 ? 1.0 : -1.0);
  }
}

TEST(SimPaperTable11, ThirtyThreeRpmIdealOnesNonuniformTwoZero) {
  EXPECT_EQ(countsBothPaths(example7(kRpm100Over3, 4, false)), (std::vector<std::int64_t>{1, 1, 1, 1}));
  EXPECT_EQ(countsBothPaths(example7(kRpm100Over3, 4, true)), (std::vector<std::int64_t>{2, 0, 2, 0}));
}

TEST(SimPaperTable11, PatternRepeatsForAWholeDayOfRevolutions) {
  // 18 samples per revolution; the pattern 2,0 holds for every revolution (no drift of the grid)
  const auto counts = countsBothPaths(example7(kRpm100Over3, 18 * 50, true));
  for (std::size_t n = 0; n < counts.size(); ++n) {
    ASSERT_EQ(counts[n], n % 2 == 0 ? 2 : 0) << "n=" << n + 1;
  }
}

TEST(SimPaperTable12, SixteenRpmIdealZeroOneNonuniformOneOneZeroZero) {
  EXPECT_EQ(countsBothPaths(example7(kRpm50Over3, 4, false)), (std::vector<std::int64_t>{0, 1, 0, 1}));
  EXPECT_EQ(countsBothPaths(example7(kRpm50Over3, 4, true)), (std::vector<std::int64_t>{1, 1, 0, 0}));
}

// Example 7, 600 rpm: one revolution per sample, so the count is P whatever the misplacement.
TEST(SimPaperExample7, SixHundredRpmAlwaysCountsP) {
  for (const char* pattern : {"alternating", "random", "eccentric"}) {
    sim::SimRequest r = simtest::request(kP, kTs, 600.0, 100);
    simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}, {"pattern", pattern}});
    for (auto c : countsBothPaths(r)) {
      ASSERT_EQ(c, kP) << pattern;
    }
  }
}

// Eq 32: a moving average over one revolution (Navg = 60/(w Ts)) cancels the misplacement:
// at 33.33 rpm, 18 samples per revolution average to exactly 1 count per sample.
TEST(SimPaperEq32, AverageOverOneRevolutionCancelsNonuniformity) {
  sim::SimRequest r = simtest::request(kP, kTs, kRpm100Over3, 18 * 10);
  simtest::addEffect(r, "nonuniformity", {{"theta_e", "1"}});  // random offsets
  const auto counts = countsBothPaths(r);
  for (std::size_t n = 0; n + 18 <= counts.size(); ++n) {
    std::int64_t s = 0;
    for (std::size_t k = n; k < n + 18; ++k) {
      s += counts[k];
    }
    ASSERT_EQ(s, 18) << "window starting at sample " << n + 1;
  }
}

}  // namespace
}  // namespace rwtacho
