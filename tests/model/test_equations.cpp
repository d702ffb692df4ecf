// Table 1 quantities and the identities of eqs 1-5, 9, 10 (double forms, rwtacho::model).
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>

#include "rwtacho/model/equations.hpp"

namespace m = rwtacho::model;

namespace {
constexpr int kP = 18;
constexpr double kTs = 0.1;
}  // namespace

// Table 1: P = 18, Ts = 0.1 s, w_M,1CNT = 33.33 rpm.
TEST(PaperTable1, OneCountSpeedIsThirtyThreePointThreeRpm) {
  EXPECT_NEAR(m::oneCountRpm(kP, kTs), 100.0 / 3.0, 1e-12);
  EXPECT_NEAR(m::pulseSpacingDeg(kP), 20.0, 1e-12);
}

TEST(PaperTable1, MeasuredSpeedIsSixtyCountsOverPTs) {
  EXPECT_NEAR(m::measuredRpm(0.0, kP, kTs), 0.0, 1e-12);
  EXPECT_NEAR(m::measuredRpm(1.0, kP, kTs), 100.0 / 3.0, 1e-12);
  EXPECT_NEAR(m::measuredRpm(2.0, kP, kTs), 200.0 / 3.0, 1e-12);
  EXPECT_NEAR(m::measuredRpm(18.0, kP, kTs), 600.0, 1e-9);  // one revolution per sample
  // w_M,PN1+N2 for N = PN1 + N2 = 1 (Table 1's last row)
  EXPECT_NEAR(m::speedOfCountRpm(1, kP, kTs), 100.0 / 3.0, 1e-12);
}

// eq 1: w*6*Ts = N1*360 + N2*360/P + phi_rem, 0 <= phi_rem < 360/P.
TEST(Eq1, SixHundredRpmIsOneRevolutionPerSample) {
  const m::Decomposition d = m::decompose(600.0, kP, kTs);
  EXPECT_EQ(d.n1, 1);
  EXPECT_EQ(d.n2, 0);
  EXPECT_NEAR(d.phiRemDeg, 0.0, 1e-9);
  EXPECT_EQ(d.nominalCount(kP), 18);
}

TEST(Eq1, DecompositionReassemblesTheSampleAngle) {
  for (double rpm : {0.0, 1.0, 16.0, 34.0, 66.0, 123.456, 599.0, 601.5, 1234.5, 5999.9}) {
    const m::Decomposition d = m::decompose(rpm, kP, kTs);
    EXPECT_GE(d.phiRemDeg, 0.0);
    EXPECT_LT(d.phiRemDeg, m::pulseSpacingDeg(kP));
    EXPECT_GE(d.n2, 0);
    EXPECT_LT(d.n2, kP);
    const double angle = static_cast<double>(d.n1) * 360.0 + static_cast<double>(d.n2) * 20.0 + d.phiRemDeg;
    EXPECT_NEAR(angle, m::degPerSample(rpm, kTs), 1e-9) << rpm << " rpm";
  }
}

// 700 rpm = 420 deg = 1*360 + 3*20 + 0; 34 rpm = 20.4 = 0*360 + 1*20 + 0.4 (Table 9).
TEST(Eq1, SevenHundredRpmAndThirtyFourRpm) {
  const m::Decomposition a = m::decompose(700.0, kP, kTs);
  EXPECT_EQ(a.n1, 1);
  EXPECT_EQ(a.n2, 3);
  EXPECT_NEAR(a.phiRemDeg, 0.0, 1e-9);
  const m::Decomposition b = m::decompose(34.0, kP, kTs);
  EXPECT_EQ(b.n1, 0);
  EXPECT_EQ(b.n2, 1);
  EXPECT_NEAR(b.phiRemDeg, 0.4, 1e-9);
}

// Negative speed (reverse rotation) decomposes its magnitude.
TEST(Eq1, ReverseRotationDecomposesTheMagnitude) {
  const m::Decomposition d = m::decompose(-50.0, kP, kTs);
  EXPECT_EQ(d.n2, 1);
  EXPECT_NEAR(d.phiRemDeg, 10.0, 1e-9);
}

// eq 2: phi_ref(n) = mod(w*6*Ts*n, 360) = mod((N2*360/P + phi_rem) n, 360).
TEST(Eq2, PhiRefWrapsAtOneRevolution) {
  EXPECT_NEAR(m::phiRefDeg(50.0, kTs, 12), 0.0, 1e-9);  // 12 * 30 = 360
  EXPECT_NEAR(m::phiRefDeg(50.0, kTs, 13), 30.0, 1e-9);
  EXPECT_NEAR(m::phiRefDeg(660.0, kTs, 1), 36.0, 1e-9);  // N1 = 1 drops out: 396 - 360
  EXPECT_NEAR(m::phiRefDeg(50.0, kTs, 1, 350.0), 20.0, 1e-9);
  EXPECT_NEAR(m::phiRefDeg(-50.0, kTs, 1), 330.0, 1e-9);
}

// eqs 3-5 with Example 4: phi(n-1) = 0.5 deg -> a = 0, theta_s = 0.5; 33.33 rpm -> phi_rem = 0,
// N2 = 1, phi(n) = 20 (a + N2) + theta_s + phi_rem = 20.5 deg; theta_f = theta_s + phi_rem.
TEST(Eq3To5, ExampleFourAngles) {
  EXPECT_NEAR(m::thetaStartDeg(0.5, kP), 0.5, 1e-12);
  EXPECT_NEAR(m::thetaStartDeg(19.6, kP), 19.6, 1e-12);
  EXPECT_NEAR(m::thetaStartDeg(40.0, kP), 0.0, 1e-12);
  EXPECT_NEAR(m::thetaStartDeg(-0.5, kP), 19.5, 1e-12);
  const m::Decomposition d = m::decompose(100.0 / 3.0, kP, kTs);
  const double thetaS = m::thetaStartDeg(0.5, kP);
  const double phiN = 20.0 * static_cast<double>(0 + d.n2) + thetaS + d.phiRemDeg;  // eq 4
  EXPECT_NEAR(phiN, 20.5, 1e-9);
  EXPECT_NEAR(m::phiRefDeg(100.0 / 3.0, kTs, 1, 0.5), phiN, 1e-9);
  EXPECT_NEAR(m::thetaFinishDeg(thetaS, d.phiRemDeg), 0.5, 1e-9);  // eq 5
}

// Table 1 / eq 11: the measured speed of k counts, w_M = 60 k/(P Ts), is exactly k counts per
// sample: eq 1 gives N = k and phi_rem = 0, and eqs 6/7 count k in every sample. In double the
// speed is often a hair below (60/(24*0.1) = 24.999999999999996 rpm turns 14.999999999999998 deg
// for a 15 deg spacing); eq 1's tie rule (decompose's snapRel) must still see a whole spacing.
TEST(Eq11, MeasuredSpeedOfKCountsDecomposesToExactlyKCounts) {
  for (int p : {8, 18, 24, 30, 36, 64}) {
    for (double ts : {0.1, 0.125, 0.2}) {
      for (int k = 0; k <= 3 * p; ++k) {
        const double rpm = m::measuredRpm(k, p, ts);
        const m::Decomposition d = m::decompose(rpm, p, ts);
        ASSERT_EQ(d.nominalCount(p), k) << "P " << p << " Ts " << ts << " k " << k;
        ASSERT_DOUBLE_EQ(d.phiRemDeg, 0.0) << "P " << p << " Ts " << ts << " k " << k;
        for (std::int64_t n = 1; n <= 5; ++n) {
          ASSERT_EQ(m::idealCount(rpm, p, ts, n), k) << "P " << p << " Ts " << ts << " k " << k;
        }
      }
    }
  }
}

// eq 9: mcnt_exact = w P Ts / 60 = PN1 + N2 + P phi_rem / 360; eq 10: N <= mcnt_exact <= N+1.
TEST(Eq9And10, ExactCountLiesBetweenTheTwoIdealCounts) {
  EXPECT_NEAR(m::mcntExact(50.0, kP, kTs), 1.5, 1e-12);
  EXPECT_NEAR(m::mcntExact(35.0, kP, kTs), 1.05, 1e-12);
  EXPECT_NEAR(m::mcntExact(600.0, kP, kTs), 18.0, 1e-12);
  for (double rpm : {0.5, 35.0, 50.0, 65.0, 250.0, 777.7}) {
    const m::Decomposition d = m::decompose(rpm, kP, kTs);
    const double x = m::mcntExact(rpm, kP, kTs);
    EXPECT_NEAR(x, static_cast<double>(d.nominalCount(kP)) + kP * d.phiRemDeg / 360.0, 1e-9) << rpm;
    const m::CountRange r = m::idealCountRange(rpm, kP, kTs);
    EXPECT_LE(static_cast<double>(r.lo), x);
    EXPECT_GE(static_cast<double>(r.hi), x);
    EXPECT_EQ(r.hi, r.lo + 1);
  }
}

// eq 8 on its own: phi_rem / (360/P).
TEST(Eq8, FractionOfNPlusOneIsPhiRemOverSpacing) {
  EXPECT_NEAR(m::fractionOfNPlus1(0.0, kP), 0.0, 1e-12);
  EXPECT_NEAR(m::fractionOfNPlus1(1.0, kP), 1.0 / 20.0, 1e-12);
  EXPECT_NEAR(m::fractionOfNPlus1(10.0, kP), 0.5, 1e-12);
  EXPECT_NEAR(m::fractionOfNPlus1(19.0, kP), 19.0 / 20.0, 1e-12);
}

// Beyond the paper: the misplacement in spacings and the precondition of eq 20.
TEST(CountBand, MisplacementInSpacingsAndEq20Limit) {
  EXPECT_NEAR(m::misplacementInSpacings(1.0, kP), 0.1, 1e-12);  // e for theta_e = 1 deg
  EXPECT_NEAR(m::maxThetaEForEq20Deg(kP), 10.0, 1e-12);         // 180/P
  EXPECT_NEAR(m::misplacementInSpacings(m::maxThetaEForEq20Deg(kP), kP), 1.0, 1e-12);
}

TEST(CountBand, FloorAndCeilOfTheWidenedExactCount) {
  const m::CountRange a = m::countBand(1.02, 0.1);  // 34 rpm, theta_e 1 deg
  EXPECT_EQ(a.lo, 0);
  EXPECT_EQ(a.hi, 2);
  const m::CountRange b = m::countBand(1.98, 0.1);  // 66 rpm
  EXPECT_EQ(b.lo, 1);
  EXPECT_EQ(b.hi, 3);
  const m::CountRange c = m::countBand(1.5, 0.1);  // 50 rpm: misplacement cannot show
  EXPECT_EQ(c.lo, 1);
  EXPECT_EQ(c.hi, 2);
  const m::CountRange d = m::countBand(0.05, 0.1);  // clamped at zero
  EXPECT_EQ(d.lo, 0);
  EXPECT_EQ(d.hi, 1);
  const m::CountRange e = m::countBand(2.0, 0.0);  // ideal, exact
  EXPECT_EQ(e.lo, 2);
  EXPECT_EQ(e.hi, 2);
}
