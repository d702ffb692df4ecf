// Section 2.1 of Son 2021 (ideal tacho): Examples 1-3, Tables 2 and 3, eqs 1-16.
// Every expected number is typed in from the paper (P = 18, Ts = 0.1 s, Table 1); each table is
// checked through the equation functions and through the exact forward model.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "model_test_support.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"

namespace m = rwtacho::model;

namespace {

constexpr int kP = 18;
constexpr double kTs = 0.1;

std::vector<std::int64_t> forward(const m::PulseGeometry& g, double startDeg, double rpm, std::size_t n) {
  std::vector<std::int64_t> out(n);
  m::forwardCounts(g, startDeg, rpm, kTs, out.data(), n);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Example 1 / eq 13: 50 rpm turns 30 deg per sample = 0*360 + 1*20 + 10.
// ---------------------------------------------------------------------------------------------
TEST(Example1, FiftyRpmTurnsThirtyDegreesPerSample) { EXPECT_NEAR(m::degPerSample(50.0, kTs), 30.0, 1e-12); }

TEST(Example1, FiftyRpmDecomposesToN1ZeroN2OnePhiRemTen) {
  const m::Decomposition d = m::decompose(50.0, kP, kTs);
  EXPECT_EQ(d.n1, 0);
  EXPECT_EQ(d.n2, 1);
  EXPECT_NEAR(d.phiRemDeg, 10.0, 1e-9);
  EXPECT_EQ(d.nominalCount(kP), 1);
}

// ---------------------------------------------------------------------------------------------
// Table 2: mcnt at 50 rpm.
//   n  phi_ref  f(phi_rem,n)  mcnt  mrpm
//   1   30      0 (0-0)       1     33.333
//   2   60      1 (1-0)       2     66.666
//   3   90      0 (1-1)       1     33.333
//   4  120      1 (2-1)       2     66.666
// ---------------------------------------------------------------------------------------------
namespace {
struct Table2Row {
  int n;
  double phiRefDeg;
  int fColumn;
  int fMinuend;
  int fSubtrahend;
  std::int64_t mcnt;
  double mrpm;
};
constexpr std::array<Table2Row, 4> kTable2{{
    {1, 30.0, 0, 0, 0, 1, 33.333},
    {2, 60.0, 1, 1, 0, 2, 66.666},
    {3, 90.0, 0, 1, 1, 1, 33.333},
    {4, 120.0, 1, 2, 1, 2, 66.666},
}};
}  // namespace

TEST(PaperTable2, FiftyRpmCountsAlternateOneTwoThroughEqs6And7) {
  for (const Table2Row& row : kTable2) {
    EXPECT_EQ(m::idealCount(50.0, kP, kTs, row.n), row.mcnt) << "n = " << row.n;
  }
}

TEST(PaperTable2, FiftyRpmCountsAlternateOneTwoInForwardModel) {
  const std::vector<std::int64_t> c = forward(m::PulseGeometry::ideal(kP), 0.0, 50.0, kTable2.size());
  for (std::size_t i = 0; i < kTable2.size(); ++i) {
    EXPECT_EQ(c[i], kTable2[i].mcnt) << "n = " << kTable2[i].n;
  }
}

TEST(PaperTable2, PhiRefColumnIsEq2) {
  for (const Table2Row& row : kTable2) {
    EXPECT_NEAR(m::phiRefDeg(50.0, kTs, row.n), row.phiRefDeg, 1e-9) << "n = " << row.n;
  }
}

TEST(PaperTable2, MrpmColumnIsTable1SpeedOfTheCount) {
  for (const Table2Row& row : kTable2) {
    EXPECT_NEAR(m::measuredRpm(static_cast<double>(row.mcnt), kP, kTs), row.mrpm, 1e-3) << "n = " << row.n;
  }
}

// The f column of Table 2 is not the value of eq 7 (which is -10, 0, -10, 0 here) but the
// indicator [f >= 0], printed as floor(n phi_rem / (360/P)) - floor((n-1) phi_rem / (360/P)).
TEST(PaperTable2, FColumnIsTheIndicatorOfEq7AsADifferenceOfFloors) {
  const double phiRem = m::decompose(50.0, kP, kTs).phiRemDeg;
  const double s = m::pulseSpacingDeg(kP);
  for (const Table2Row& row : kTable2) {
    const double f = m::switchingFunction(phiRem, row.n, kP);
    EXPECT_EQ(f >= 0.0 ? 1 : 0, row.fColumn) << "n = " << row.n;
    EXPECT_EQ(static_cast<int>(std::floor(row.n * phiRem / s + 1e-12)), row.fMinuend) << "n = " << row.n;
    EXPECT_EQ(static_cast<int>(std::floor((row.n - 1) * phiRem / s + 1e-12)), row.fSubtrahend) << "n = " << row.n;
  }
  // eq 7's own values for phi_rem = 10, 360/P = 20: mod(10 (n-1), 20) + 10 - 20.
  EXPECT_NEAR(m::switchingFunction(phiRem, 1, kP), -10.0, 1e-9);
  EXPECT_NEAR(m::switchingFunction(phiRem, 2, kP), 0.0, 1e-9);
  EXPECT_NEAR(m::switchingFunction(phiRem, 3, kP), -10.0, 1e-9);
  EXPECT_NEAR(m::switchingFunction(phiRem, 4, kP), 0.0, 1e-9);
}

// Regression: 50 rpm computed from Example 1's 30 deg per sample is 49.999999999999993 in
// double. Eq 7 sits exactly on f = 0 at n = 2, 4 (a pulse on phi(n)); idealCount used to miss it
// and returned 1, 1, 2, 1. The tie is now decided like decompose() decides phi_rem.
TEST(PaperTable2, CountsHoldForRpmComputedFromThirtyDegreesPerSample) {
  const double rpm = 30.0 / (6.0 * kTs);
  ASSERT_NE(rpm, 50.0);  // the point of the test: one ulp below
  for (const Table2Row& row : kTable2) {
    EXPECT_EQ(m::idealCount(rpm, kP, kTs, row.n), row.mcnt) << "n = " << row.n;
  }
  const std::vector<std::int64_t> c = forward(m::PulseGeometry::ideal(kP), 0.0, rpm, kTable2.size());
  for (std::size_t i = 0; i < kTable2.size(); ++i) {
    EXPECT_EQ(c[i], kTable2[i].mcnt);
  }
}

// ---------------------------------------------------------------------------------------------
// Example 2: between 33.33 and 66.66 rpm mcnt is 1 or 2.
// ---------------------------------------------------------------------------------------------
TEST(Example2, SpeedsBetweenOneAndTwoCountSpeedsCountOneOrTwo) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  for (double rpm = 34.0; rpm < 66.6; rpm += 0.5) {
    const std::vector<std::int64_t> c = forward(g, 0.0, rpm, 60);
    bool sawOne = false;
    bool sawTwo = false;
    for (std::size_t i = 0; i < c.size(); ++i) {
      ASSERT_TRUE(c[i] == 1 || c[i] == 2) << rpm << " rpm, n = " << i + 1 << ": " << c[i];
      EXPECT_EQ(m::idealCount(rpm, kP, kTs, static_cast<std::int64_t>(i + 1)), c[i]) << rpm << " rpm";
      sawOne = sawOne || c[i] == 1;
      sawTwo = sawTwo || c[i] == 2;
    }
    EXPECT_TRUE(sawOne && sawTwo) << rpm << " rpm";
  }
}

TEST(Example2, EndpointsCountOneAtThirtyThreeAndTwoAtSixtySix) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  for (std::int64_t c : forward(g, 0.0, 100.0 / 3.0, 40)) {
    EXPECT_EQ(c, 1);
  }
  for (std::int64_t c : forward(g, 0.0, 200.0 / 3.0, 40)) {
    EXPECT_EQ(c, 2);
  }
}

// ---------------------------------------------------------------------------------------------
// Table 3: mcnt and speed relation.
//   w_real               33.33  35.00  50.00        65.00  66.66
//   phi_rem              0      1      10           19     0 (20)
//   freq of mcnt = 2     0      1/20   1/2 (10/20)  19/20  20/20
// ---------------------------------------------------------------------------------------------
namespace {
struct Table3Col {
  double rpm;
  double phiRemDeg;          // as printed; 66.66 prints "0 (20)": N2 = 2, phi_rem 0, or N2 = 1, 20
  int twosPerTwentySamples;  // freq of mcnt = 2, times 20
};
const std::array<Table3Col, 5> kTable3{{
    {100.0 / 3.0, 0.0, 0},
    {35.0, 1.0, 1},
    {50.0, 10.0, 10},
    {65.0, 19.0, 19},
    {200.0 / 3.0, 0.0, 20},
}};
}  // namespace

TEST(PaperTable3, PhiRemRowIsEq1) {
  for (const Table3Col& col : kTable3) {
    EXPECT_NEAR(m::decompose(col.rpm, kP, kTs).phiRemDeg, col.phiRemDeg, 1e-9) << col.rpm << " rpm";
  }
  // "0 (20)": 66.66 rpm is 40 deg, i.e. N2 = 2 with phi_rem 0, the same angle as N2 = 1, phi_rem 20.
  const m::Decomposition d = m::decompose(200.0 / 3.0, kP, kTs);
  EXPECT_EQ(d.n2, 2);
  EXPECT_NEAR(d.phiRemDeg, 0.0, 1e-9);
  EXPECT_NEAR(m::degPerSample(200.0 / 3.0, kTs) - 1 * m::pulseSpacingDeg(kP), 20.0, 1e-9);  // N2 = 1 reading
}

TEST(PaperTable3, FrequencyOfTwoCountsFromEq8) {
  for (const Table3Col& col : kTable3) {
    const m::Decomposition d = m::decompose(col.rpm, kP, kTs);
    const double fPlus1 = m::fractionOfNPlus1(d.phiRemDeg, kP);  // eq 8
    // mcnt = 2 is the N+1 count when N = 1 and the N count when N = 2.
    double freqOfTwo = 0.0;
    if (d.nominalCount(kP) == 1) {
      freqOfTwo = fPlus1;
    } else if (d.nominalCount(kP) == 2) {
      freqOfTwo = 1.0 - fPlus1;
    }
    EXPECT_NEAR(freqOfTwo, col.twosPerTwentySamples / 20.0, 1e-9) << col.rpm << " rpm";
  }
}

TEST(PaperTable3, FrequencyOfTwoCountsOverTwentySamplesOfEqs6And7) {
  for (const Table3Col& col : kTable3) {
    for (int windows = 1; windows <= 3; ++windows) {
      int twos = 0;
      for (int n = 1; n <= 20 * windows; ++n) {
        twos += m::idealCount(col.rpm, kP, kTs, n) == 2 ? 1 : 0;
      }
      EXPECT_EQ(twos, col.twosPerTwentySamples * windows) << col.rpm << " rpm over " << 20 * windows;
    }
  }
}

TEST(PaperTable3, FrequencyOfTwoCountsOverTwentySamplesOfForwardModel) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  for (const Table3Col& col : kTable3) {
    for (std::size_t windows = 1; windows <= 3; ++windows) {
      int twos = 0;
      for (std::int64_t c : forward(g, 0.0, col.rpm, 20 * windows)) {
        twos += c == 2 ? 1 : 0;
      }
      EXPECT_EQ(twos, col.twosPerTwentySamples * static_cast<int>(windows)) << col.rpm << " rpm";
    }
  }
}

// The same table with each speed computed from its angle per sample (20, 21, 30, 39, 40 deg over
// 6*Ts): 20/(6*0.1) is 33.33333333333333, one ulp below 100/3, and must still decompose to
// N2 = 1, phi_rem = 0 (eq 1's tie rule, decompose's snapRel), not N2 = 0, phi_rem = 19.99...
TEST(PaperTable3, RowsHoldForRpmComputedFromTheSampleAngle) {
  const double anglesDeg[] = {20.0, 21.0, 30.0, 39.0, 40.0};
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  for (std::size_t i = 0; i < kTable3.size(); ++i) {
    const double rpm = anglesDeg[i] / (6.0 * kTs);
    EXPECT_NEAR(m::decompose(rpm, kP, kTs).phiRemDeg, kTable3[i].phiRemDeg, 1e-9) << anglesDeg[i] << " deg";
    int twosEq = 0;
    int twosFwd = 0;
    const std::vector<std::int64_t> c = forward(g, 0.0, rpm, 20);
    for (int n = 1; n <= 20; ++n) {
      twosEq += m::idealCount(rpm, kP, kTs, n) == 2 ? 1 : 0;
      twosFwd += c[static_cast<std::size_t>(n - 1)] == 2 ? 1 : 0;
    }
    EXPECT_EQ(twosEq, kTable3[i].twosPerTwentySamples) << anglesDeg[i] << " deg";
    EXPECT_EQ(twosFwd, kTable3[i].twosPerTwentySamples) << anglesDeg[i] << " deg";
  }
  EXPECT_LT(20.0 / (6.0 * kTs), 100.0 / 3.0);  // the point of the test
}

// The frequency is a property of the speed, not of the start angle: any 20 consecutive samples
// from any start hold the same number of 2s (the sum over 20 samples is a count over 20*L deg,
// a whole number of spacings at these speeds).
TEST(PaperTable3, FrequencyDoesNotDependOnTheStartAngle) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  for (const Table3Col& col : kTable3) {
    for (double start = 0.0; start < 20.0; start += 0.7) {
      int twos = 0;
      for (std::int64_t c : forward(g, start, col.rpm, 20)) {
        twos += c == 2 ? 1 : 0;
      }
      EXPECT_EQ(twos, col.twosPerTwentySamples) << col.rpm << " rpm from " << start << " deg";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Example 3: 50 rpm counts 1 or 2, 83.333 rpm counts 2 or 3; mcnt = 2 means 66.66 rpm measured
// and a real speed between 33.33 and 100 rpm (eq 12).
// ---------------------------------------------------------------------------------------------
TEST(Example3, FiftyRpmCountsOneOrTwoAndEightyThreeRpmCountsTwoOrThree) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  const struct {
    double rpm;
    std::int64_t lo;
  } cases[] = {{50.0, 1}, {250.0 / 3.0, 2}};
  for (const auto& cs : cases) {
    const m::CountRange r = m::idealCountRange(cs.rpm, kP, kTs);  // eq 10
    EXPECT_EQ(r.lo, cs.lo);
    EXPECT_EQ(r.hi, cs.lo + 1);
    int seen[2] = {0, 0};
    for (std::int64_t c : forward(g, 0.0, cs.rpm, 40)) {
      ASSERT_TRUE(c == cs.lo || c == cs.lo + 1) << cs.rpm << " rpm: " << c;
      ++seen[c - cs.lo];
    }
    EXPECT_EQ(seen[0], 20);  // phi_rem = 10 deg: half of the samples each (eq 8)
    EXPECT_EQ(seen[1], 20);
  }
}

TEST(Example3, TwoCountsMeasureSixtySixRpm) { EXPECT_NEAR(m::measuredRpm(2.0, kP, kTs), 200.0 / 3.0, 1e-9); }

TEST(Example3, TwoCountsMeanThirtyThreeToHundredRpmByEq12) {
  const m::SpeedBounds b = m::speedBoundsIdeal(m::measuredRpm(2.0, kP, kTs), kP, kTs);
  EXPECT_NEAR(b.lo, 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(b.hi, 100.0, 1e-9);
}

// Sweep the forward model over speeds 25..110 rpm (0.05 rpm steps) and every start angle of one
// spacing (0.01 deg steps): a count of 2 occurs only inside 33.33..100 rpm, and it does occur at
// the first grid speed above 33.33 and the last below 100, so the range of Example 3 is tight.
TEST(Example3, TwoCountsOccurExactlyBetweenThirtyThreeAndHundredRpm) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  double minRpm = 1e9;
  double maxRpm = -1e9;
  for (int k = 500; k <= 2200; ++k) {  // k/20 rpm
    const double rpm = k / 20.0;
    const m::AngleNdeg step = m::toNdeg(m::degPerSample(rpm, kTs));
    for (m::AngleNdeg phi0 = 0; phi0 < 20 * m::kNdegPerDeg; phi0 += m::kNdegPerDeg / 100) {
      if (g.countBetween(phi0, phi0 + step) == 2) {
        minRpm = std::min(minRpm, rpm);
        maxRpm = std::max(maxRpm, rpm);
        break;
      }
    }
  }
  EXPECT_GT(minRpm, 100.0 / 3.0);
  EXPECT_LE(minRpm, 100.0 / 3.0 + 0.05);
  EXPECT_LT(maxRpm, 100.0);
  EXPECT_GE(maxRpm, 100.0 - 0.05);
}

// ---------------------------------------------------------------------------------------------
// eq 11: one count of resolution is 60/(P Ts) = 33.33 rpm, the speed at which phi_rem = 360/P.
// ---------------------------------------------------------------------------------------------
TEST(Eq11, ResolutionIsTheSpeedWherePhiRemReachesOneSpacing) {
  EXPECT_NEAR(m::resolutionRpm(kP, kTs), 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(m::degPerSample(m::resolutionRpm(kP, kTs), kTs), m::pulseSpacingDeg(kP), 1e-9);
}

// ---------------------------------------------------------------------------------------------
// eqs 14-16: an Navg moving average resolves phi_rem = k/Navg * 360/P, a speed resolution of
// w_M,1CNT / Navg. 50 rpm needs 2 samples; 35 and 65 rpm need 20 (section 2.1 text).
// ---------------------------------------------------------------------------------------------
TEST(Eq15, ResolvablePhiRemIsKOverNavgSpacings) {
  EXPECT_NEAR(m::resolvablePhiRemDeg(1, 2, kP), 10.0, 1e-12);    // 50 rpm
  EXPECT_NEAR(m::resolvablePhiRemDeg(1, 20, kP), 1.0, 1e-12);    // 35 rpm
  EXPECT_NEAR(m::resolvablePhiRemDeg(19, 20, kP), 19.0, 1e-12);  // 65 rpm
  EXPECT_NEAR(m::resolvablePhiRemDeg(20, 20, kP), 20.0, 1e-12);
}

TEST(Eq16, AverageResolutionIsOneCountSpeedOverNavg) {
  EXPECT_NEAR(m::averageResolutionRpm(kP, kTs, 1), 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(m::averageResolutionRpm(kP, kTs, 2), 50.0 / 3.0, 1e-9);
  EXPECT_NEAR(m::averageResolutionRpm(kP, kTs, 20), 5.0 / 3.0, 1e-9);
}

TEST(Eq16, FiftyRpmNeedsTwoSamplesThirtyFiveAndSixtyFiveNeedTwenty) {
  EXPECT_EQ(m::samplesToResolve(50.0, kP, kTs, 100), 2);
  EXPECT_EQ(m::samplesToResolve(35.0, kP, kTs, 100), 20);
  EXPECT_EQ(m::samplesToResolve(65.0, kP, kTs, 100), 20);
  // Example 7's text: at 33.33 rpm the ideal tacho needs no average, at 16.66 rpm two samples.
  EXPECT_EQ(m::samplesToResolve(100.0 / 3.0, kP, kTs, 100), 1);
  EXPECT_EQ(m::samplesToResolve(50.0 / 3.0, kP, kTs, 100), 2);
  // Nothing up to maxAvg: 35 rpm with only 19 samples allowed.
  EXPECT_EQ(m::samplesToResolve(35.0, kP, kTs, 19), 0);
}

// Forward model: the average over samplesToResolve() consecutive samples equals mcnt_exact
// (eq 9) for every window position, i.e. it recovers the speed exactly.
TEST(Eq16, AverageOverSamplesToResolveIsExactForEveryWindow) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  for (double rpm : {50.0, 35.0, 65.0}) {
    const int navg = m::samplesToResolve(rpm, kP, kTs, 100);
    ASSERT_GT(navg, 0);
    const std::vector<std::int64_t> c = forward(g, 0.0, rpm, 200);
    for (std::size_t start = 0; start + static_cast<std::size_t>(navg) <= c.size(); ++start) {
      std::int64_t sum = 0;
      for (int i = 0; i < navg; ++i) {
        sum += c[start + static_cast<std::size_t>(i)];
      }
      EXPECT_NEAR(static_cast<double>(sum) / navg, m::mcntExact(rpm, kP, kTs), 1e-12)
          << rpm << " rpm, window from sample " << start + 1;
    }
  }
}

// Eq 16 as a bound: for every window length the ideal average is within one count / Navg of
// mcnt_exact, i.e. the average speed is within w_M,1CNT / Navg of the true speed.
TEST(Eq16, IdealAverageErrorIsBelowOneCountOverNavg) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(kP);
  for (double rpm : {35.0, 41.3, 65.0, 123.4}) {
    const std::vector<std::int64_t> c = forward(g, 3.3, rpm, 120);
    for (int navg = 1; navg <= 40; ++navg) {
      for (std::size_t start = 0; start + static_cast<std::size_t>(navg) <= c.size(); ++start) {
        std::int64_t sum = 0;
        for (int i = 0; i < navg; ++i) {
          sum += c[start + static_cast<std::size_t>(i)];
        }
        const double avgRpm = m::measuredRpm(static_cast<double>(sum) / navg, kP, kTs);
        EXPECT_LT(std::fabs(avgRpm - rpm), m::averageResolutionRpm(kP, kTs, navg)) << rpm << " rpm, Navg " << navg;
      }
    }
  }
}
