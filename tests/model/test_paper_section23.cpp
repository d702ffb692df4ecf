// Section 2.3 of Son 2021 (non-uniformity and moving average): Example 7, Tables 10-12, the
// 600 rpm case and eq 32. Expected values typed in from the paper (P = 18, Ts = 0.1 s).
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "model_test_support.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"

namespace m = rwtacho::model;
namespace t = rwtacho::model::test;

namespace {

constexpr int kP = 18;
constexpr double kTs = 0.1;
constexpr double kThetaE = 1.0;

std::vector<std::int64_t> forward(const m::PulseGeometry& g, double startDeg, double rpm, std::size_t n) {
  std::vector<std::int64_t> out(n);
  m::forwardCounts(g, startDeg, rpm, kTs, out.data(), n);
  return out;
}

// The count of sample n predicted by the equations alone: eq 1 (N, phi_rem), eqs 3 and 5
// (theta_s, theta_f), eqs 17-19 (regions) and Table 5 for the one pulse each end region can
// affect, moved by the sign of its offset (every offset here is +-theta_e).
std::int64_t table5Count(double phiPrevDeg, double rpm, const std::vector<double>& offsets) {
  const double s = m::pulseSpacingDeg(kP);
  const m::Decomposition d = m::decompose(rpm, kP, kTs);
  const auto a = static_cast<std::int64_t>(std::floor(phiPrevDeg / s + 1e-12));
  const double thetaS = m::thetaStartDeg(phiPrevDeg, kP);
  const double thetaF = m::thetaFinishDeg(thetaS, d.phiRemDeg);
  const m::StartRegion sr = m::classifyStart(thetaS, kP, kThetaE);
  const m::FinishRegion fr = m::classifyFinish(thetaF, kP, kThetaE);
  auto shiftOf = [&](std::int64_t k) {
    const double o = offsets[static_cast<std::size_t>(m::floorMod(k, kP))];
    return o > 0.0 ? m::Shift::Plus : (o < 0.0 ? m::Shift::Minus : m::Shift::None);
  };
  const std::int64_t startPulse = sr == m::StartRegion::S1 ? a : a + 1;
  const int fi = static_cast<int>(fr);
  const std::int64_t finishPulse = a + d.n2 + (fi == 0 ? 0 : (fi == 5 ? 2 : 1));
  return d.nominalCount(kP) + m::table5StartChange(sr, shiftOf(startPulse)) +
         m::table5FinishChange(fr, shiftOf(finishPulse));
}

std::int64_t windowSum(const std::vector<std::int64_t>& c, std::size_t from, std::size_t len) {
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < len; ++i) {
    sum += c[from + i];
  }
  return sum;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Table 10: tacho pulse generation angle. ideal 0, 20, 40, 60, 80, ...; non-uniform 1, 19, 41,
// 59, 81, ...
// ---------------------------------------------------------------------------------------------
TEST(PaperTable10, NonUniformPulsesAlternatePlusAndMinusOneDegree) {
  const m::PulseGeometry g = t::geometryFromOffsets(t::table10Offsets());
  const double nonUniform[] = {1.0, 19.0, 41.0, 59.0, 81.0};
  const double ideal[] = {0.0, 20.0, 40.0, 60.0, 80.0};
  const m::PulseGeometry gi = m::PulseGeometry::ideal(kP);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(g.sortedPosition(i), m::toNdeg(nonUniform[i]));
    EXPECT_EQ(gi.sortedPosition(i), m::toNdeg(ideal[i]));
  }
  EXPECT_EQ(g.sortedPosition(17), m::toNdeg(339.0));
}

// ---------------------------------------------------------------------------------------------
// Table 11: mcnt at 33.33 rpm.   n  phi_ref  ideal  non-uniform
//                                1  20       1      2
//                                2  40       1      0
//                                3  60       1      2
//                                4  80       1      0
// ---------------------------------------------------------------------------------------------
namespace {
struct Table1xRow {
  std::int64_t n;
  double phiRefDeg;
  std::int64_t ideal;
  std::int64_t nonUniform;
};
constexpr Table1xRow kTable11[] = {{1, 20, 1, 2}, {2, 40, 1, 0}, {3, 60, 1, 2}, {4, 80, 1, 0}};
constexpr Table1xRow kTable12[] = {{1, 10, 0, 1}, {2, 20, 1, 1}, {3, 30, 0, 0}, {4, 40, 1, 0}};
constexpr double kRpm11 = 100.0 / 3.0;
constexpr double kRpm12 = 50.0 / 3.0;
}  // namespace

TEST(PaperTable11, ThirtyThreeRpmCountsThroughTheEquations) {
  for (const Table1xRow& row : kTable11) {
    EXPECT_NEAR(m::phiRefDeg(kRpm11, kTs, row.n), row.phiRefDeg, 1e-9);
    EXPECT_EQ(m::idealCount(kRpm11, kP, kTs, row.n), row.ideal) << "n = " << row.n;
    EXPECT_EQ(table5Count(m::phiRefDeg(kRpm11, kTs, row.n - 1), kRpm11, t::table10Offsets()), row.nonUniform)
        << "n = " << row.n;
  }
}

TEST(PaperTable11, ThirtyThreeRpmCountsInForwardModel) {
  const std::vector<std::int64_t> ideal = forward(m::PulseGeometry::ideal(kP), 0.0, kRpm11, 4);
  const std::vector<std::int64_t> non = forward(t::geometryFromOffsets(t::table10Offsets()), 0.0, kRpm11, 4);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(ideal[i], kTable11[i].ideal) << "n = " << i + 1;
    EXPECT_EQ(non[i], kTable11[i].nonUniform) << "n = " << i + 1;
  }
}

// ---------------------------------------------------------------------------------------------
// Table 12: mcnt at 16.66 rpm.   n  phi_ref  ideal  non-uniform
//                                1  10       0      1
//                                2  20       1      1
//                                3  30       0      0
//                                4  40       1      0
// ---------------------------------------------------------------------------------------------
TEST(PaperTable12, SixteenRpmCountsThroughTheEquations) {
  for (const Table1xRow& row : kTable12) {
    EXPECT_NEAR(m::phiRefDeg(kRpm12, kTs, row.n), row.phiRefDeg, 1e-9);
    EXPECT_EQ(m::idealCount(kRpm12, kP, kTs, row.n), row.ideal) << "n = " << row.n;
    EXPECT_EQ(table5Count(m::phiRefDeg(kRpm12, kTs, row.n - 1), kRpm12, t::table10Offsets()), row.nonUniform)
        << "n = " << row.n;
  }
}

TEST(PaperTable12, SixteenRpmCountsInForwardModel) {
  const std::vector<std::int64_t> ideal = forward(m::PulseGeometry::ideal(kP), 0.0, kRpm12, 4);
  const std::vector<std::int64_t> non = forward(t::geometryFromOffsets(t::table10Offsets()), 0.0, kRpm12, 4);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(ideal[i], kTable12[i].ideal) << "n = " << i + 1;
    EXPECT_EQ(non[i], kTable12[i].nonUniform) << "n = " << i + 1;
  }
}

// Example 7's text: at 33.33 rpm the ideal tacho needs no average (every count is 1), the
// non-uniform one does; at 16.66 rpm the ideal tacho needs 2 samples, the Table 10 tacho 4.
TEST(Example7, AveragesNeededForTable10PulsesAtThirtyThreeAndSixteenRpm) {
  const m::PulseGeometry gi = m::PulseGeometry::ideal(kP);
  const m::PulseGeometry gn = t::geometryFromOffsets(t::table10Offsets());
  const std::vector<std::int64_t> i33 = forward(gi, 0.0, kRpm11, 72);
  const std::vector<std::int64_t> n33 = forward(gn, 0.0, kRpm11, 72);
  const std::vector<std::int64_t> i16 = forward(gi, 0.0, kRpm12, 72);
  const std::vector<std::int64_t> n16 = forward(gn, 0.0, kRpm12, 72);
  bool single33Exact = true;
  bool pair16Exact = true;
  for (std::size_t k = 0; k + 4 <= 72; ++k) {
    EXPECT_EQ(windowSum(i33, k, 1), 1);  // ideal, 33.33 rpm: exact without averaging
    EXPECT_EQ(windowSum(n33, k, 2), 2);  // Table 10 tacho, 33.33 rpm: 2 samples suffice here
    EXPECT_EQ(windowSum(i16, k, 2), 1);  // ideal, 16.66 rpm: 2 samples
    EXPECT_EQ(windowSum(n16, k, 4), 2);  // Table 10 tacho, 16.66 rpm: 4 samples
    single33Exact = single33Exact && windowSum(n33, k, 1) == 1;
    pair16Exact = pair16Exact && windowSum(n16, k, 2) == 1;
  }
  EXPECT_FALSE(single33Exact);  // Table 11: 2, 0, 2, 0
  EXPECT_FALSE(pair16Exact);    // Table 12: 1+1, 0+0
}

// ---------------------------------------------------------------------------------------------
// 600 rpm: one revolution per sample, so the count is always P = 18 whatever the misplacement.
// ---------------------------------------------------------------------------------------------
TEST(Example7, SixHundredRpmAlwaysCountsEighteen) {
  EXPECT_EQ(m::idealCount(600.0, kP, kTs, 1), 18);
  for (std::int64_t c : forward(t::geometryFromOffsets(t::table10Offsets()), 0.0, 600.0, 50)) {
    EXPECT_EQ(c, 18);
  }
  t::Rng rng(600);
  for (int trial = 0; trial < 200; ++trial) {
    // any misplacement at all, even far beyond 180/P (pulses reordered)
    const double thetaE = trial < 100 ? kThetaE : 40.0;
    const m::PulseGeometry g = t::geometryFromOffsets(t::randomOffsets(rng, kP, thetaE));
    for (std::int64_t c : forward(g, rng.uniform(0.0, 360.0), 600.0, 20)) {
      ASSERT_EQ(c, 18) << "trial " << trial;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// eq 32: |phi(n+Navg) - phi(n)| >= 360, Navg >= 60/(w Ts). At 33.33 rpm: 18 samples.
// ---------------------------------------------------------------------------------------------
TEST(Eq32, ThirtyThreeRpmNeedsEighteenSamples) {
  EXPECT_EQ(m::samplesForFullRevolution(100.0 / 3.0, kTs), 18);
  EXPECT_EQ(m::samplesForFullRevolution(50.0 / 3.0, kTs), 36);
  EXPECT_EQ(m::samplesForFullRevolution(600.0, kTs), 1);
  EXPECT_EQ(m::samplesForFullRevolution(50.0, kTs), 12);
  EXPECT_EQ(m::samplesForFullRevolution(35.0, kTs), 18);  // 360/21 = 17.1
  EXPECT_EQ(m::samplesForFullRevolution(-50.0, kTs), 12);
  EXPECT_EQ(m::samplesForFullRevolution(0.0, kTs), 0);
  for (double rpm : {100.0 / 3.0, 35.0, 50.0, 123.0}) {
    const std::int64_t n = m::samplesForFullRevolution(rpm, kTs);
    EXPECT_GE(m::degPerSample(rpm, kTs) * static_cast<double>(n), 360.0 - 1e-9) << rpm;
    EXPECT_LT(m::degPerSample(rpm, kTs) * static_cast<double>(n - 1), 360.0) << rpm;
  }
}

// 33.33 rpm computed from 20 deg per sample is one ulp below 100/3; eq 32 still gives 18 (the
// 360 deg tie is decided like eq 1's, not by 1e-15 deg of rounding).
TEST(Eq32, ThirtyThreeRpmComputedFromTwentyDegreesPerSampleNeedsEighteen) {
  const double rpm = 20.0 / (6.0 * kTs);
  ASSERT_LT(rpm, 100.0 / 3.0);
  EXPECT_EQ(m::samplesForFullRevolution(rpm, kTs), 18);
  EXPECT_EQ(m::samplesForFullRevolution(360.0 / 7.0 / (6.0 * kTs), kTs), 7);
}

// At 33.33 and 16.66 rpm the eq 32 window is exactly one revolution, and the average over it is
// mcnt_exact for every window position with the Table 10 pulses.
TEST(Eq32, FullRevolutionWindowCancelsTable10Misplacement) {
  const m::PulseGeometry g = t::geometryFromOffsets(t::table10Offsets());
  for (double rpm : {kRpm11, kRpm12}) {
    const auto navg = static_cast<std::size_t>(m::samplesForFullRevolution(rpm, kTs));
    const std::vector<std::int64_t> c = forward(g, 0.37, rpm, 3 * navg);
    for (std::size_t k = 0; k + navg <= c.size(); ++k) {
      EXPECT_NEAR(static_cast<double>(windowSum(c, k, navg)) / static_cast<double>(navg), m::mcntExact(rpm, kP, kTs),
                  1e-12)
          << rpm << " rpm from sample " << k + 1;
    }
  }
}

// What eq 32 does and does not buy. The sum of Navg consecutive counts is one count over the
// window angle A = Navg * w*6*Ts (the half-open intervals telescope), so the window average has
// the single-count error of A divided by Navg: |avg - mcnt_exact| < (1 + e)/Navg, e = 2 theta_e P/360.
// Misplacement is cancelled exactly only when A is a whole number of revolutions (then the sum is
// P * A/360 for any misplacement). A window longer than one revolution but not a whole number of
// them keeps the misplacement term: the ideal 1/Navg bound (eq 16) can be exceeded.
// Constructed case: 34 rpm (20.4 deg, mcnt_exact 1.02), Navg = 51 >= 18 (eq 32), A = 1040.4 deg
// = 52.02 spacings; phi(n-1) = 19.5 with the pulse at 20 moved to 19 counts 51, an error of
// 1.02/51 > 1/51 (the ideal tacho counts 52 there, error 0.02/51).
TEST(Eq32, WindowOverOneRevolutionCanStillExceedTheIdealBound) {
  const double rpm = 34.0;
  const std::size_t navg = 51;
  ASSERT_GE(static_cast<std::int64_t>(navg), m::samplesForFullRevolution(rpm, kTs));
  std::vector<double> offsets(kP, 0.0);
  offsets[1] = -kThetaE;
  const std::vector<std::int64_t> non = forward(t::geometryFromOffsets(offsets), 19.5, rpm, navg);
  const std::vector<std::int64_t> ideal = forward(m::PulseGeometry::ideal(kP), 19.5, rpm, navg);
  const double x = m::mcntExact(rpm, kP, kTs);
  const double e = m::misplacementInSpacings(kThetaE, kP);
  const double errNon = std::fabs(static_cast<double>(windowSum(non, 0, navg)) / navg - x);
  const double errIdeal = std::fabs(static_cast<double>(windowSum(ideal, 0, navg)) / navg - x);
  EXPECT_EQ(windowSum(non, 0, navg), 51);
  EXPECT_EQ(windowSum(ideal, 0, navg), 52);
  EXPECT_LT(errIdeal, 1.0 / navg);
  EXPECT_GT(errNon, 1.0 / navg);        // the ideal bound fails ...
  EXPECT_LT(errNon, (1.0 + e) / navg);  // ... the non-uniform one holds
}
