// Section 2.2 of Son 2021 (non-uniform tacho): Tables 4-9, Examples 4-6, eqs 17-31.
// Expected values are typed in from the paper (P = 18, Ts = 0.1 s, theta_e = 1 deg). Each table
// is checked through the equation functions and through the exact forward model; the exhaustive
// region enumeration of Tables 4, 6 and 8 is in test_region_bruteforce.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <initializer_list>
#include <vector>

#include "model_test_support.hpp"
#include "paper_tables.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"

namespace m = rwtacho::model;
namespace t = rwtacho::model::test;
using m::FinishRegion;
using m::Shift;
using m::StartRegion;

namespace {

constexpr int kP = 18;
constexpr double kTs = 0.1;
constexpr double kThetaE = 1.0;
constexpr double kS = 20.0;  // 360/P

using t::kFinishes;
using t::kStarts;
using t::setOf;
constexpr Shift kShifts[] = {Shift::Minus, Shift::None, Shift::Plus};
const char* name(StartRegion s) { return t::regionName(s); }
const char* name(FinishRegion f) { return t::regionName(f); }

m::AngleNdeg nd(double deg) { return m::toNdeg(deg); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Table 4: mcnt (ideal), relative to PN1+N2; "-" = impossible pair.
//        F1  F2  F3  F4  F5  F6
//   S1   0   0   0   +1  -   -
//   S2   -   0   0   +1  +1  -
//   S3   -   -   0   +1  +1  +1
// ---------------------------------------------------------------------------------------------

TEST(PaperTable4, IdealCountPerRegionPair) {
  for (int si = 0; si < 3; ++si) {
    for (int fi = 0; fi < 6; ++fi) {
      EXPECT_EQ(m::table4IdealChange(kStarts[si], kFinishes[fi]).bits, t::paperTable4(si, fi).bits)
          << name(kStarts[si]) << "-" << name(kFinishes[fi]);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Table 5: mcnt change (non-uniform), relative to PN1+N2, for the relevant pulse moved by
// -theta_e, 0, +theta_e.
// ---------------------------------------------------------------------------------------------
namespace {
constexpr int kTable5Start[3][3] = {{0, 0, 1}, {0, 0, 0}, {-1, 0, 0}};
constexpr int kTable5Finish[6][3] = {{0, 0, -1}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {2, 1, 1}};
}  // namespace

TEST(PaperTable5, CountChangePerRegionAndShift) {
  for (int si = 0; si < 3; ++si) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m::table5StartChange(kStarts[si], kShifts[k]), kTable5Start[si][k])
          << name(kStarts[si]) << " col " << k;
    }
  }
  for (int fi = 0; fi < 6; ++fi) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m::table5FinishChange(kFinishes[fi], kShifts[k]), kTable5Finish[fi][k])
          << name(kFinishes[fi]) << " col " << k;
    }
  }
}

// Forward model: P = 18, N1 = 0, N2 = 1, start spacing a = 2 (phi(n-1) = 40 + theta_s). One
// representative point per region; the pulse(s) that region can affect are moved by -1/0/+1 deg
// and the other end is held in a region whose contribution is known from Table 4.
namespace {
struct RegionProbe {
  double thetaSDeg;        // from pulse a
  double thetaFRelDeg;     // phi(n) - (a + N2) * 360/P, in [0, 2*360/P)
  std::vector<int> moved;  // pulse indices moved together by the column's shift
  int otherEndBase;        // the other end's contribution, Table 4 (ideal)
};
constexpr int kA = 2;
constexpr int kN2 = 1;

int forwardChange(const RegionProbe& p, int shiftIndex) {
  std::vector<double> offsets(kP, 0.0);
  for (int k : p.moved) {
    offsets[static_cast<std::size_t>(k)] = (shiftIndex - 1) * kThetaE;
  }
  const m::PulseGeometry g = t::geometryFromOffsets(offsets);
  const double phi0 = kA * kS + p.thetaSDeg;
  const double phi1 = (kA + kN2) * kS + p.thetaFRelDeg;
  return static_cast<int>(g.countBetween(nd(phi0), nd(phi1))) - kN2 - p.otherEndBase;
}
}  // namespace

TEST(PaperTable5, ForwardModelReproducesEachStartRow) {
  const RegionProbe probes[3] = {
      {0.5, 10.0, {kA}, 0},           // S1, finish in F2 (0)
      {10.0, 15.0, {kA, kA + 1}, 0},  // S2, finish in F2; both neighbours moved
      {19.5, 30.0, {kA + 1}, 1},      // S3, finish in F5 (+1)
  };
  for (int si = 0; si < 3; ++si) {
    ASSERT_EQ(m::classifyStart(probes[si].thetaSDeg, kP, kThetaE), kStarts[si]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(forwardChange(probes[si], k), kTable5Start[si][k]) << name(kStarts[si]) << " col " << k;
    }
  }
}

TEST(PaperTable5, ForwardModelReproducesEachFinishRow) {
  const RegionProbe probes[6] = {
      {0.5, 0.7, {kA + kN2}, 0},                      // F1 from S1 (pulse a held ideal)
      {10.0, 15.0, {kA + kN2, kA + kN2 + 1}, 0},      // F2 from S2
      {10.0, 19.5, {kA + kN2 + 1}, 0},                // F3 from S2
      {10.0, 20.5, {kA + kN2 + 1}, 0},                // F4 from S2
      {10.0, 25.0, {kA + kN2 + 1, kA + kN2 + 2}, 0},  // F5 from S2
      {19.5, 39.3, {kA + kN2 + 2}, 0},                // F6 from S3 (pulse a+1 held ideal)
  };
  for (int fi = 0; fi < 6; ++fi) {
    const RegionProbe& p = probes[fi];
    ASSERT_EQ(m::classifyFinish(p.thetaFRelDeg, kP, kThetaE), kFinishes[fi]);
    ASSERT_GE(p.thetaFRelDeg - p.thetaSDeg, 0.0);  // a valid phi_rem (eq 1)
    ASSERT_LT(p.thetaFRelDeg - p.thetaSDeg, kS);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(forwardChange(p, k), kTable5Finish[fi][k]) << name(kFinishes[fi]) << " col " << k;
    }
  }
}

// Eq 17-19 close S1, F1 and F4 at theta_e, but under the half-open convention their +theta_e
// cells of Table 5 need theta < theta_e: at theta_s = theta_e the pulse moved by +theta_e lands
// exactly on phi(n-1) and is not counted (no +1), and at theta_f = theta_e it lands exactly on
// phi(n) and is still counted (no -1). The closed ends behave like S2/F2. (Table 6 is unaffected:
// the interior of each region reaches every listed change.)
TEST(PaperTable5, ClosedThetaEEndsOfS1AndF1BehaveLikeS2AndF2) {
  const RegionProbe startAtEnd{kThetaE, 10.0, {kA}, 0};        // S1 by eq 17, finish in F2
  const RegionProbe finishAtEnd{0.5, kThetaE, {kA + kN2}, 0};  // F1 by eq 18, from S1
  ASSERT_EQ(m::classifyStart(startAtEnd.thetaSDeg, kP, kThetaE), StartRegion::S1);
  ASSERT_EQ(m::classifyFinish(finishAtEnd.thetaFRelDeg, kP, kThetaE), FinishRegion::F1);
  EXPECT_EQ(forwardChange(startAtEnd, 2), 0);   // Table 5 says +1 for S1, +theta_e
  EXPECT_EQ(forwardChange(finishAtEnd, 2), 0);  // Table 5 says -1 for F1, +theta_e
  // a hair inside, Table 5 holds
  EXPECT_EQ(forwardChange({kThetaE - 1e-6, 10.0, {kA}, 0}, 2), 1);
  EXPECT_EQ(forwardChange({0.5, kThetaE - 1e-6, {kA + kN2}, 0}, 2), -1);
}

// ---------------------------------------------------------------------------------------------
// Table 6: mcnt (non-uniform) per region pair, relative to PN1+N2.
//        F1        F2     F3        F4        F5     F6
//   S1   -1,0,+1   0,+1   0,+1,+2   0,+1,+2   -      -
//   S2   -         0      0,+1      0,+1      +1     -
//   S3   -         -      -1,0,+1   -1,0,+1   0,+1   0,+1,+2
// ---------------------------------------------------------------------------------------------

TEST(PaperTable6, CountsPerRegionPair) {
  for (int si = 0; si < 3; ++si) {
    for (int fi = 0; fi < 6; ++fi) {
      EXPECT_EQ(m::table6Changes(kStarts[si], kFinishes[fi]).bits, t::paperTable6(si, fi).bits)
          << name(kStarts[si]) << "-" << name(kFinishes[fi]);
    }
  }
}

// The worked sentence under Table 5: S1-F1 is -1 (0 + -1), 0 (0+0 or +1-1), +1 (+1+0).
TEST(PaperTable6, S1F1IsTheSumOfTable5StartAndFinishChanges) {
  EXPECT_EQ(m::table5StartChange(StartRegion::S1, Shift::None) + m::table5FinishChange(FinishRegion::F1, Shift::Plus),
            -1);
  EXPECT_EQ(m::table5StartChange(StartRegion::S1, Shift::Plus) + m::table5FinishChange(FinishRegion::F1, Shift::Plus),
            0);
  EXPECT_EQ(m::table5StartChange(StartRegion::S1, Shift::Plus) + m::table5FinishChange(FinishRegion::F1, Shift::None),
            1);
}

// ---------------------------------------------------------------------------------------------
// Example 4 and Table 7: 33.33 rpm turns 20 deg; phi(n-1) = 0.5 -> phi(n) = 20.5, an S1-F1
// pair counting 1 (ideal). With the pulses moved to -1/0/+1 deg and 19/20/21 deg:
//            19   20   21
//   -1 deg   1    1    0
//    0 deg   1    1    0
//   +1 deg   2    2    1
// ---------------------------------------------------------------------------------------------
namespace {
constexpr std::int64_t kTable7[3][3] = {{1, 1, 0}, {1, 1, 0}, {2, 2, 1}};
}  // namespace

TEST(Example4, ThirtyThreeRpmFromHalfDegreeIsS1F1CountingOne) {
  const double rpm = 100.0 / 3.0;
  EXPECT_NEAR(m::degPerSample(rpm, kTs), 20.0, 1e-9);
  EXPECT_NEAR(m::phiRefDeg(rpm, kTs, 1, 0.5), 20.5, 1e-9);
  const m::Decomposition d = m::decompose(rpm, kP, kTs);
  const double thetaS = m::thetaStartDeg(0.5, kP);
  EXPECT_EQ(m::classifyStart(thetaS, kP, kThetaE), StartRegion::S1);
  EXPECT_EQ(m::classifyFinish(m::thetaFinishDeg(thetaS, d.phiRemDeg), kP, kThetaE), FinishRegion::F1);
  EXPECT_EQ(m::table4IdealChange(StartRegion::S1, FinishRegion::F1).bits, setOf({0}).bits);
  std::int64_t c = 0;
  m::forwardCounts(m::PulseGeometry::ideal(kP), 0.5, rpm, kTs, &c, 1);
  EXPECT_EQ(c, 1);
}

TEST(PaperTable7, MisplacedPulsesThroughTable5) {
  const std::int64_t n = m::decompose(100.0 / 3.0, kP, kTs).nominalCount(kP);
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      EXPECT_EQ(n + m::table5StartChange(StartRegion::S1, kShifts[row]) +
                    m::table5FinishChange(FinishRegion::F1, kShifts[col]),
                kTable7[row][col])
          << "row " << row << " col " << col;
    }
  }
}

TEST(PaperTable7, MisplacedPulsesInForwardModel) {
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      std::vector<double> offsets(kP, 0.0);
      offsets[0] = row - 1.0;  // the pulse at 0 deg: -1, 0, +1
      offsets[1] = col - 1.0;  // the pulse at 20 deg: 19, 20, 21
      const m::PulseGeometry g = t::geometryFromOffsets(offsets);
      EXPECT_EQ(g.countBetween(nd(0.5), nd(20.5)), kTable7[row][col]) << "row " << row << " col " << col;
      std::int64_t c = 0;
      m::forwardCounts(g, 0.5, 100.0 / 3.0, kTs, &c, 1);
      EXPECT_EQ(c, kTable7[row][col]);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Table 8: the pairs giving -1 or +2 and the phi_rem range where each can occur.
//   S1-F1 -1   0 <= phi_rem <= theta_e
//   S1-F3 +2   360/P - 2 theta_e <= phi_rem < 360/P
//   S1-F4 +2   360/P - theta_e <= phi_rem < 360/P
//   S3-F3 -1   0 <= phi_rem <= theta_e
//   S3-F4 -1   0 <= phi_rem <= 2 theta_e
//   S3-F6 +2   360/P - theta_e <= phi_rem < 360/P
// ---------------------------------------------------------------------------------------------

TEST(PaperTable8, AnomalyPairsAreExactlyTheTable6EntriesWithMinusOneOrPlusTwo) {
  int found = 0;
  for (StartRegion s : kStarts) {
    for (FinishRegion f : kFinishes) {
      for (int anomaly : {-1, 2}) {
        bool inTable8 = false;
        for (const t::Table8Row& row : t::kPaperTable8) {
          inTable8 = inTable8 || (row.s == s && row.f == f && row.anomaly == anomaly);
        }
        EXPECT_EQ(t::paperTable6(static_cast<int>(s), static_cast<int>(f)).has(anomaly), inTable8)
            << name(s) << "-" << name(f);
        EXPECT_EQ(m::table8AnomalyRange(s, f, anomaly, kP, kThetaE).valid, inTable8) << name(s) << "-" << name(f);
        found += inTable8 ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(found, 6);
}

TEST(PaperTable8, PhiRemRangesFromTheRegionIntervals) {
  for (double thetaE : {1.0, 0.5, 3.0}) {
    for (const t::Table8Row& row : t::kPaperTable8) {
      const m::PhiRemRange r = m::table8AnomalyRange(row.s, row.f, row.anomaly, kP, thetaE);
      ASSERT_TRUE(r.valid) << name(row.s) << "-" << name(row.f);
      EXPECT_NEAR(r.loDeg, row.lo(kS, thetaE), 1e-9) << name(row.s) << "-" << name(row.f);
      EXPECT_NEAR(r.hiDeg, row.hi(kS, thetaE), 1e-9) << name(row.s) << "-" << name(row.f);
    }
  }
}

// The text under Table 8: -1 only for phi_rem <= 2 theta_e, +2 only for phi_rem >= 360/P - 2 theta_e.
TEST(PaperTable8, MinusOneNeedsPhiRemBelowTwoThetaEAndPlusTwoAboveSpacingMinusTwoThetaE) {
  for (const t::Table8Row& row : t::kPaperTable8) {
    const m::PhiRemRange r = m::table8AnomalyRange(row.s, row.f, row.anomaly, kP, kThetaE);
    if (row.anomaly == -1) {
      EXPECT_LE(r.hiDeg, 2.0 * kThetaE + 1e-12);
    } else {
      EXPECT_GE(r.loDeg, kS - 2.0 * kThetaE - 1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Example 5 and Table 9: theta_e = 1 deg, 34 rpm or 66 rpm, N2 = 1; phi(n-1) in 0..20 puts
// F1-F3 in 20..40 and F4-F6 in 40..60.
//          w_real  phi_rem  phi(n-1)  phi(n)
//   S1-F1  34      0.4      0         20.4
//   S1-F3  66      19.6     0         39.6
//   S1-F4  66      19.6     0.4       40
//   S3-F3  34      0.4      19.2      39.6
//   S3-F4  34      0.4      19.6      40
//   S3-F6  66      19.6     19.2      58.8
// ---------------------------------------------------------------------------------------------
namespace {
struct Table9Row {
  StartRegion s;
  FinishRegion f;
  int anomaly;  // Table 8's anomaly for the pair
  double rpm;
  double phiRemDeg;
  double phiPrevDeg;
  double phiDeg;
};
constexpr Table9Row kTable9[] = {
    {StartRegion::S1, FinishRegion::F1, -1, 34.0, 0.4, 0.0, 20.4},
    {StartRegion::S1, FinishRegion::F3, 2, 66.0, 19.6, 0.0, 39.6},
    {StartRegion::S1, FinishRegion::F4, 2, 66.0, 19.6, 0.4, 40.0},
    {StartRegion::S3, FinishRegion::F3, -1, 34.0, 0.4, 19.2, 39.6},
    {StartRegion::S3, FinishRegion::F4, -1, 34.0, 0.4, 19.6, 40.0},
    {StartRegion::S3, FinishRegion::F6, 2, 66.0, 19.6, 19.2, 58.8},
};

// Regions from the angles themselves: a = floor(phi(n-1) / 20), theta_f = phi(n) - 20 (a + N2).
FinishRegion finishOf(const Table9Row& row) {
  const double a = std::floor(row.phiPrevDeg / kS);
  const double n2 = static_cast<double>(m::decompose(row.rpm, kP, kTs).n2);
  return m::classifyFinish(row.phiDeg - kS * (a + n2), kP, kThetaE);
}
std::uint64_t achievable(double phiPrevDeg, double phiDeg) {
  const m::AngleNdeg te = nd(kThetaE);
  const m::AngleNdeg a = nd(phiPrevDeg);
  const m::AngleNdeg b = nd(phiDeg);
  return t::countsOverShiftPatterns(a, b, kP, te, t::pulsesNearEnds(a, b, kP, te));
}
}  // namespace

TEST(Example5, ThirtyFourAndSixtySixRpmHaveN2One) {
  for (double rpm : {34.0, 66.0}) {
    const m::Decomposition d = m::decompose(rpm, kP, kTs);
    EXPECT_EQ(d.n1, 0);
    EXPECT_EQ(d.n2, 1);
  }
  // From phi(n-1) in [0, 20): phi(n) in [20, 40) is F1-F3 and [40, 60) is F4-F6.
  for (double rpm : {34.0, 66.0}) {
    const double phiRem = m::decompose(rpm, kP, kTs).phiRemDeg;
    for (double phiPrev = 0.05; phiPrev < 20.0; phiPrev += 0.1) {
      const double phi = phiPrev + m::degPerSample(rpm, kTs);
      const FinishRegion f = m::classifyFinish(m::thetaFinishDeg(m::thetaStartDeg(phiPrev, kP), phiRem), kP, kThetaE);
      EXPECT_EQ(static_cast<int>(f) < 3, phi < 40.0) << rpm << " rpm from " << phiPrev;
      EXPECT_GE(phi, 20.0);
      EXPECT_LT(phi, 60.0);
    }
  }
}

TEST(PaperTable9, PhiRemColumnIsEq1AndEachRowIsOneSample) {
  for (const Table9Row& row : kTable9) {
    EXPECT_NEAR(m::decompose(row.rpm, kP, kTs).phiRemDeg, row.phiRemDeg, 1e-9) << row.rpm;
    EXPECT_NEAR(row.phiDeg - row.phiPrevDeg, m::degPerSample(row.rpm, kTs), 1e-9) << row.phiPrevDeg;
  }
}

TEST(PaperTable9, PhiRemOfEachRowLiesInItsTable8Range) {
  for (const Table9Row& row : kTable9) {
    const m::PhiRemRange r = m::table8AnomalyRange(row.s, row.f, row.anomaly, kP, kThetaE);
    ASSERT_TRUE(r.valid);
    EXPECT_GE(row.phiRemDeg, r.loDeg) << name(row.s) << "-" << name(row.f);
    EXPECT_LE(row.phiRemDeg, r.hiDeg) << name(row.s) << "-" << name(row.f);
  }
}

// Rows 1-5 are what the paper says: the angles fall in the named region pair, and moving the
// pulses next to the two ends by -1/0/+1 deg does produce the pair's Table 8 anomaly.
TEST(PaperTable9, FirstFiveRowsFallInTheirRegionPairAndShowTheirAnomaly) {
  for (std::size_t i = 0; i < 5; ++i) {
    const Table9Row& row = kTable9[i];
    const double thetaS = m::thetaStartDeg(row.phiPrevDeg, kP);
    EXPECT_EQ(m::classifyStart(thetaS, kP, kThetaE), row.s) << "row " << i + 1;
    EXPECT_EQ(finishOf(row), row.f) << "row " << i + 1;
    const m::Decomposition d = m::decompose(row.rpm, kP, kTs);
    EXPECT_NEAR(m::thetaFinishDeg(thetaS, d.phiRemDeg) + kS * static_cast<double>(d.n2),
                row.phiDeg - kS * std::floor(row.phiPrevDeg / kS), 1e-9);  // eq 5 agrees
    EXPECT_TRUE(t::hasCount(achievable(row.phiPrevDeg, row.phiDeg), d.nominalCount(kP) + row.anomaly))
        << "row " << i + 1 << ": no pattern gives " << row.anomaly;
  }
}

// Paper erratum (Table 9, last row): phi(n-1) = 19.2 -> phi(n) = 58.8 deg is S3-F5, not S3-F6:
// F6 is 59 <= phi(n) < 60 here (eq 19), and no misplacement within 1 deg gives the +2 count
// there. From 19.2 deg, 66 rpm cannot reach F6 at all (it needs phi_rem >= 19.8). A row that is
// S3-F6 at 66 rpm: phi(n-1) = 19.6 -> phi(n) = 59.2, where +2 does occur.
TEST(PaperTable9, LastRowAnglesFallInS3F5NotS3F6) {
  const Table9Row& row = kTable9[5];
  EXPECT_EQ(m::classifyStart(m::thetaStartDeg(row.phiPrevDeg, kP), kP, kThetaE), StartRegion::S3);
  EXPECT_EQ(finishOf(row), FinishRegion::F5);
  EXPECT_EQ(m::classifyFinish(m::thetaFinishDeg(m::thetaStartDeg(row.phiPrevDeg, kP), row.phiRemDeg), kP, kThetaE),
            FinishRegion::F5);
  const std::uint64_t seen = achievable(row.phiPrevDeg, row.phiDeg);
  EXPECT_FALSE(t::hasCount(seen, 1 + 2));  // N = 1: no +2
  EXPECT_TRUE(t::hasCount(seen, 1 + 1));
  EXPECT_TRUE(t::hasCount(seen, 1 + 0));  // S3-F5 of Table 6: 0, +1

  const Table9Row fixed{StartRegion::S3, FinishRegion::F6, 2, 66.0, 19.6, 19.6, 59.2};
  EXPECT_EQ(m::classifyStart(m::thetaStartDeg(fixed.phiPrevDeg, kP), kP, kThetaE), StartRegion::S3);
  EXPECT_EQ(finishOf(fixed), FinishRegion::F6);
  EXPECT_TRUE(t::hasCount(achievable(fixed.phiPrevDeg, fixed.phiDeg), 1 + 2));
}

// ---------------------------------------------------------------------------------------------
// eq 20 and eq 21: PN1+N2-1 <= mcnt <= PN1+N2+2; w_M - 3 w_M,1CNT <= w_real <= w_M + 3 w_M,1CNT.
// ---------------------------------------------------------------------------------------------
TEST(Eq20, CountRangeIsNMinusOneToNPlusTwo) {
  for (double rpm : {34.0, 50.0, 66.0}) {
    const m::CountRange r = m::nonuniformCountRange(rpm, kP, kTs);
    EXPECT_EQ(r.lo, 0) << rpm;
    EXPECT_EQ(r.hi, 3) << rpm;
  }
  const m::CountRange r = m::nonuniformCountRange(600.0, kP, kTs);
  EXPECT_EQ(r.lo, 17);
  EXPECT_EQ(r.hi, 20);
}

TEST(Eq21, CoarseBoundIsThreeOneCountSpeedsEachSide) {
  const m::SpeedBounds b = m::speedBoundsNonuniformCoarse(200.0 / 3.0, kP, kTs);
  EXPECT_NEAR(b.lo, 200.0 / 3.0 - 100.0, 1e-9);
  EXPECT_NEAR(b.hi, 200.0 / 3.0 + 100.0, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// eqs 22-29: where the anomalies happen and what they cost. N = PN1+N2 = 1, theta_e = 1 deg:
//   eq 22: -1 possible for 33.33 <= w_real <= 33.33 + 3.33
//   eq 26: +2 possible for 66.67 - 3.33 <= w_real <= 66.67
//   eq 23: w_M,PN1+N2-1 = 60/Ts (N1 + N2/P - 1/P) = 0 rpm
//   eq 25: w_M,1CNT <= w_real - w_M,N-1 <= w_M,1CNT + w_e
//   eq 29: -w_M,1CNT - w_e <= w_real - w_M,N+2 <= -w_M,1CNT
// ---------------------------------------------------------------------------------------------
TEST(Eq31, MisplacementSpeedErrorIsThreePointThreeRpm) {
  EXPECT_NEAR(m::misplacementSpeedErrorRpm(kThetaE, kTs), 10.0 / 3.0, 1e-12);
  EXPECT_NEAR(m::misplacementSpeedErrorRpm(0.0, kTs), 0.0, 1e-12);
  EXPECT_NEAR(m::misplacementSpeedErrorRpm(2.0, 0.125), 60.0 / 360.0 * 4.0 / 0.125, 1e-12);
}

TEST(Eq22And26, AnomalySpeedRanges) {
  const double we = 10.0 / 3.0;
  const m::SpeedBounds lo = m::minusOneSpeedRange(1, kP, kTs, kThetaE);
  EXPECT_NEAR(lo.lo, 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(lo.hi, 100.0 / 3.0 + we, 1e-9);
  const m::SpeedBounds hi = m::plusTwoSpeedRange(1, kP, kTs, kThetaE);
  EXPECT_NEAR(hi.lo, 200.0 / 3.0 - we, 1e-9);
  EXPECT_NEAR(hi.hi, 200.0 / 3.0, 1e-9);
  // eq 22's width is the phi_rem range 0..2 theta_e of Table 8 turned into speed.
  EXPECT_NEAR(lo.hi - lo.lo, 2.0 * kThetaE / (6.0 * kTs), 1e-9);
}

TEST(Eq23And24, SpeedAndErrorOfMinusOneCounts) {
  // eq 23 for N1 = 0, N2 = 1 and for N1 = 1, N2 = 4 (N = 22).
  EXPECT_NEAR(m::speedOfCountRpm(0, kP, kTs), 60.0 / kTs * (0.0 + 1.0 / 18.0 - 1.0 / 18.0), 1e-9);
  EXPECT_NEAR(m::speedOfCountRpm(21, kP, kTs), 60.0 / kTs * (1.0 + 4.0 / 18.0 - 1.0 / 18.0), 1e-9);
  // eq 24: w_real - w_M,N-1 = 60/Ts (phi_rem/360 + 1/P), for phi_rem in 0..2 theta_e (eq 22).
  for (double phiRem : {0.0, 0.4, 1.0, 2.0}) {
    const double wReal = 60.0 / kTs * (0.0 + 1.0 / 18.0 + phiRem / 360.0);  // eq 1 for N1 = 0, N2 = 1
    EXPECT_NEAR(wReal - m::speedOfCountRpm(0, kP, kTs), 60.0 / kTs * (phiRem / 360.0 + 1.0 / 18.0), 1e-9);
    const m::SpeedBounds band = m::minusOneErrorBand(kP, kTs, kThetaE);  // eq 25 (ends included)
    EXPECT_GE(wReal - m::speedOfCountRpm(0, kP, kTs), band.lo - 1e-9) << phiRem;
    EXPECT_LE(wReal - m::speedOfCountRpm(0, kP, kTs), band.hi + 1e-9) << phiRem;
  }
}

TEST(Eq25, MinusOneErrorBandIsOneCountToOneCountPlusWe) {
  const m::SpeedBounds b = m::minusOneErrorBand(kP, kTs, kThetaE);
  EXPECT_NEAR(b.lo, 100.0 / 3.0, 1e-9);
  EXPECT_NEAR(b.hi, 100.0 / 3.0 + 10.0 / 3.0, 1e-9);
}

// Paper typo (eq 27): printed "w_M,PN1+N2+1 = 60/Ts (N1 + N2/P + 2/P)". The right side is the
// speed of PN1+N2+2 counts, not of PN1+N2+1.
TEST(Eq27Typo, PrintedRightSideIsTheSpeedOfNPlusTwoCounts) {
  const struct { std::int64_t n1, n2; } cases[] = {{0, 1}, {1, 4}, {2, 17}};
  for (const auto& cs : cases) {
    const double printedRhs =
        60.0 / kTs * (static_cast<double>(cs.n1) + static_cast<double>(cs.n2) / 18.0 + 2.0 / 18.0);
    const std::int64_t n = kP * cs.n1 + cs.n2;
    EXPECT_NEAR(m::speedOfCountRpm(n + 2, kP, kTs), printedRhs, 1e-9);
    EXPECT_GT(std::fabs(m::speedOfCountRpm(n + 1, kP, kTs) - printedRhs), 30.0);  // not the +1 speed
  }
}

// Paper typo (eq 28/29): printed "w_real - w_M,PN1+N2-1 = 60/Ts (phi_rem/360 - 2/P)". The left
// side must be w_real - w_M,PN1+N2+2; w_real - w_M,PN1+N2-1 is eq 24's +1/P form.
TEST(Eq28Typo, PrintedRightSideIsTheErrorOfNPlusTwoCounts) {
  const std::int64_t n1 = 0;
  const std::int64_t n2 = 1;
  const std::int64_t n = kP * n1 + n2;
  for (double phiRem : {kS - 2.0 * kThetaE, 18.6, 19.6, 19.999}) {  // eq 26's range
    const double wReal = 60.0 / kTs * (static_cast<double>(n1) + static_cast<double>(n2) / 18.0 + phiRem / 360.0);
    const double printedRhs = 60.0 / kTs * (phiRem / 360.0 - 2.0 / 18.0);
    EXPECT_NEAR(wReal - m::speedOfCountRpm(n + 2, kP, kTs), printedRhs, 1e-9) << phiRem;
    EXPECT_GT(std::fabs(wReal - m::speedOfCountRpm(n - 1, kP, kTs) - printedRhs), 90.0) << phiRem;
    // eq 29 with the corrected left side (ends included)
    const m::SpeedBounds band = m::plusTwoErrorBand(kP, kTs, kThetaE);
    EXPECT_GE(wReal - m::speedOfCountRpm(n + 2, kP, kTs), band.lo - 1e-9) << phiRem;
    EXPECT_LE(wReal - m::speedOfCountRpm(n + 2, kP, kTs), band.hi + 1e-9) << phiRem;
  }
}

TEST(Eq29, PlusTwoErrorBandIsMinusOneCountMinusWeToMinusOneCount) {
  const m::SpeedBounds b = m::plusTwoErrorBand(kP, kTs, kThetaE);
  EXPECT_NEAR(b.lo, -100.0 / 3.0 - 10.0 / 3.0, 1e-9);
  EXPECT_NEAR(b.hi, -100.0 / 3.0, 1e-9);
}

// Eq 30 is missing from the text; combining eq 12 (counts N, N+1) with eqs 25 and 29 (counts
// N-1, N+2) gives |w_real - w_M| <= w_M,1CNT + w_e.
TEST(Eq30Missing, CombinedBoundIsTheUnionOfEq12Eq25AndEq29) {
  const double w1 = m::oneCountRpm(kP, kTs);
  const m::SpeedBounds e25 = m::minusOneErrorBand(kP, kTs, kThetaE);
  const m::SpeedBounds e29 = m::plusTwoErrorBand(kP, kTs, kThetaE);
  const double lo = std::min({-w1, e25.lo, e29.lo});
  const double hi = std::max({w1, e25.hi, e29.hi});
  const double wM = 200.0 / 3.0;
  const m::SpeedBounds b = m::speedBoundsNonuniform(wM, kP, kTs, kThetaE);
  EXPECT_NEAR(b.lo, wM + lo, 1e-9);
  EXPECT_NEAR(b.hi, wM + hi, 1e-9);
  EXPECT_NEAR(hi, w1 + m::misplacementSpeedErrorRpm(kThetaE, kTs), 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Example 6: theta_e = 1 deg, mcnt = 2 -> w_M = 66.66 rpm, real speed 30 .. 103.33 rpm, i.e.
// Example 3's range widened by w_e = 3.33 rpm each side.
// ---------------------------------------------------------------------------------------------
TEST(Example6, TwoCountsMeanThirtyToHundredThreeRpm) {
  const double wM = m::measuredRpm(2.0, kP, kTs);
  EXPECT_NEAR(wM, 200.0 / 3.0, 1e-9);
  const m::SpeedBounds b = m::speedBoundsNonuniform(wM, kP, kTs, kThetaE);
  EXPECT_NEAR(b.lo, 30.0, 1e-9);
  EXPECT_NEAR(b.hi, 310.0 / 3.0, 1e-9);
  const m::SpeedBounds ideal = m::speedBoundsIdeal(wM, kP, kTs);
  EXPECT_NEAR(ideal.lo - b.lo, 10.0 / 3.0, 1e-9);
  EXPECT_NEAR(b.hi - ideal.hi, 10.0 / 3.0, 1e-9);
}

// The range is reached: with the paper's own Table 10 pulses (1, 19, 41, 59, ...), 30.05 rpm
// (18.03 deg) counts 2 from phi(n-1) = 0.98 (pulses 1 and 19), and 103.30 rpm (61.98 deg)
// counts only 2 from phi(n-1) = 19.01 (pulses 41 and 59; 19 and 81 just outside).
TEST(Example6, EndsOfTheRangeAreReachedWithTable10Pulses) {
  const m::PulseGeometry g = t::geometryFromOffsets(t::table10Offsets());
  std::int64_t c = 0;
  m::forwardCounts(g, 0.98, 30.05, kTs, &c, 1);
  EXPECT_EQ(c, 2);
  m::forwardCounts(g, 19.01, 103.30, kTs, &c, 1);
  EXPECT_EQ(c, 2);
  // the ideal tacho cannot count 2 at either speed (eq 12: 33.33 .. 100): (0.98, 19.01] holds no
  // pulse, (19.01, 80.99] holds 20, 40, 60 and 80
  m::forwardCounts(m::PulseGeometry::ideal(kP), 0.98, 30.05, kTs, &c, 1);
  EXPECT_EQ(c, 0);
  m::forwardCounts(m::PulseGeometry::ideal(kP), 19.01, 103.30, kTs, &c, 1);
  EXPECT_EQ(c, 4);
}

// Sweep with the Table 10 pulses: speeds 25..110 rpm in 0.05 rpm steps, every start angle of
// the 40 deg pattern period in 0.01 deg steps. A count of 2 occurs only inside 30..103.33 rpm,
// and at the first grid speed above 30 and the last below 103.33.
TEST(Example6, TwoCountsOccurExactlyBetweenThirtyAndHundredThreeRpmWithTable10Pulses) {
  const m::PulseGeometry g = t::geometryFromOffsets(t::table10Offsets());
  double minRpm = 1e9;
  double maxRpm = -1e9;
  for (int k = 500; k <= 2200; ++k) {
    const double rpm = k / 20.0;
    const m::AngleNdeg step = m::toNdeg(m::degPerSample(rpm, kTs));
    for (m::AngleNdeg phi0 = 0; phi0 < 40 * m::kNdegPerDeg; phi0 += m::kNdegPerDeg / 100) {
      if (g.countBetween(phi0, phi0 + step) == 2) {
        minRpm = std::min(minRpm, rpm);
        maxRpm = std::max(maxRpm, rpm);
        break;
      }
    }
  }
  EXPECT_GT(minRpm, 30.0);
  EXPECT_LE(minRpm, 30.05);
  EXPECT_LT(maxRpm, 310.0 / 3.0);
  EXPECT_GE(maxRpm, 310.0 / 3.0 - 0.05);
}
