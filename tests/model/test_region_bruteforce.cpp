// Tables 4, 6 and 8 confirmed by exhaustive enumeration with the exact forward model.
//
// For a configuration (P, theta_e, N1, N2, start spacing a) the enumeration places phi(n-1) at
// a*360/P + theta_s with theta_s on a grid of every start region S1-S3 (eq 17: the closed ends
// themselves, 1 mdeg inside each end, and every 360/P/80 between), places phi(n) at
// (a+N2)*360/P + N1*360 + theta_f with theta_f on the same kind of grid over F1-F6 (eqs 18-19),
// keeps the pairs with 0 <= phi_rem = theta_f - theta_s < 360/P (eq 1), and counts (phi(n-1),
// phi(n)] with every pattern of the relevant pulses (a, a+1, a+N2, a+N2+1, a+N2+2, mod P) moved
// by -theta_e, 0 or +theta_e (Table 5's columns; 9 levels in steps of theta_e/4 where one pulse
// plays two roles, see below). It records per region pair the achievable count changes and the
// phi_rem values where -1 and +2 occur.
//
// Findings (see docs/model.md):
//  * Tables 4 and 6 are confirmed exactly whenever 1 <= N2 <= P-2.
//  * N2 = 0: the start and finish pulses of S1-F1, S3-F3, S3-F4 are the same physical pulse (one
//    revolution apart, or the same pulse), so -1 never occurs: mcnt >= P*N1 = N.
//    N2 = P-1: likewise S1-F3, S1-F4, S3-F6 lose +2: mcnt <= P*(N1+1) = N+1.
//  * Table 8's phi_rem bounds are the exact infimum and supremum, but of its closed ends only
//    phi_rem = 0 (S1-F1, S3-F3) is reached: -1 needs phi_rem < 2 theta_e and +2 needs
//    phi_rem > 360/P - 2 theta_e strictly, as the count band (model::countBand) predicts.
#include <algorithm>
#include <cstdint>
#include <gtest/gtest.h>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "model_test_support.hpp"
#include "paper_tables.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"

namespace m = rwtacho::model;
namespace t = rwtacho::model::test;
using m::AngleNdeg;

namespace {

struct Config {
  int p;
  double thetaEDeg;
  std::int64_t n1;
  std::int64_t n2;
  std::int64_t a;
  int levels = 3;  // shift levels per pulse: 3 = Table 5's -theta_e, 0, +theta_e; 9 = steps of theta_e/4
};

struct PairResult {
  bool possible = false;
  std::uint8_t idealBits = 0;  // ChangeSet bits with every pulse at its nominal position
  std::uint8_t bits = 0;       // over all shift patterns
  bool outOfEq20 = false;      // a change outside -1..+2 (never expected for theta_e <= 180/P)
  AngleNdeg minusMin = std::numeric_limits<AngleNdeg>::max();
  AngleNdeg minusMax = std::numeric_limits<AngleNdeg>::min();
  AngleNdeg plusMin = std::numeric_limits<AngleNdeg>::max();
  AngleNdeg plusMax = std::numeric_limits<AngleNdeg>::min();
};

struct Enumeration {
  Config config;
  AngleNdeg spacing;
  AngleNdeg thetaE;
  AngleNdeg gridStep;
  PairResult pair[3][6];
};

constexpr AngleNdeg kEps = m::kNdegPerDeg / 1000;  // 1 mdeg

struct Interval {
  AngleNdeg lo, hi;
  bool loClosed, hiClosed;
};

std::vector<AngleNdeg> gridPoints(const Interval& iv, AngleNdeg step) {
  std::vector<AngleNdeg> pts;
  if (iv.loClosed) {
    pts.push_back(iv.lo);
  }
  pts.push_back(iv.lo + kEps);
  for (AngleNdeg v = iv.lo + step; v < iv.hi; v += step) {
    pts.push_back(v);
  }
  pts.push_back(iv.hi - kEps);
  if (iv.hiClosed) {
    pts.push_back(iv.hi);
  }
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  return pts;
}

Enumeration enumerate(const Config& c) {
  Enumeration e{};
  e.config = c;
  e.spacing = m::kNdegPerRev / c.p;
  e.thetaE = m::toNdeg(c.thetaEDeg);
  e.gridStep = e.spacing / 80;
  const AngleNdeg s = e.spacing;
  const AngleNdeg te = e.thetaE;
  // eq 17 (theta_s) and eqs 18-19 (theta_f from pulse a+N2), with the paper's open/closed ends.
  const Interval startIv[3] = {{0, te, true, true}, {te, s - te, false, false}, {s - te, s, true, false}};
  const Interval finishIv[6] = {
      {0, te, true, true},     {te, s - te, false, false},         {s - te, s, true, false},
      {s, s + te, true, true}, {s + te, 2 * s - te, false, false}, {2 * s - te, 2 * s, true, false}};
  std::vector<AngleNdeg> startPts[3];
  std::vector<AngleNdeg> finishPts[6];
  for (int i = 0; i < 3; ++i) {
    startPts[i] = gridPoints(startIv[i], e.gridStep);
  }
  for (int i = 0; i < 6; ++i) {
    finishPts[i] = gridPoints(finishIv[i], e.gridStep);
  }

  std::vector<int> relevant;
  for (std::int64_t k : {c.a, c.a + 1, c.a + c.n2, c.a + c.n2 + 1, c.a + c.n2 + 2}) {
    const int idx = static_cast<int>(m::floorMod(k, c.p));
    if (std::find(relevant.begin(), relevant.end(), idx) == relevant.end()) {
      relevant.push_back(idx);
    }
  }
  const auto levels = static_cast<std::size_t>(c.levels);
  const int mid = (c.levels - 1) / 2;
  std::size_t patterns = 1;
  for (std::size_t i = 0; i < relevant.size(); ++i) {
    patterns *= levels;
  }
  const std::size_t idealPattern = static_cast<std::size_t>(mid) * (patterns - 1) / (levels - 1);  // no shift
  const std::int64_t nominal = c.p * c.n1 + c.n2;

  std::vector<double> offsets(static_cast<std::size_t>(c.p), 0.0);
  for (std::size_t pat = 0; pat < patterns; ++pat) {
    std::size_t code = pat;
    for (int k : relevant) {
      offsets[static_cast<std::size_t>(k)] =
          static_cast<double>(static_cast<int>(code % levels) - mid) * c.thetaEDeg / static_cast<double>(mid);
      code /= levels;
    }
    const m::PulseGeometry g = t::geometryFromOffsets(offsets);
    for (int si = 0; si < 3; ++si) {
      for (AngleNdeg ts : startPts[si]) {
        const AngleNdeg phi0 = c.a * s + ts;
        for (int fi = 0; fi < 6; ++fi) {
          for (AngleNdeg tf : finishPts[fi]) {
            const AngleNdeg phiRem = tf - ts;
            if (phiRem < 0 || phiRem >= s) {
              continue;
            }
            const AngleNdeg phi1 = c.a * s + c.n1 * m::kNdegPerRev + c.n2 * s + tf;
            const std::int64_t change = g.countBetween(phi0, phi1) - nominal;
            PairResult& r = e.pair[si][fi];
            r.possible = true;
            if (change < -1 || change > 2) {
              r.outOfEq20 = true;
              continue;
            }
            const auto bit = static_cast<std::uint8_t>(1U << (change + 1));
            r.bits = static_cast<std::uint8_t>(r.bits | bit);
            if (pat == idealPattern) {
              r.idealBits = static_cast<std::uint8_t>(r.idealBits | bit);
            }
            if (change == -1) {
              r.minusMin = std::min(r.minusMin, phiRem);
              r.minusMax = std::max(r.minusMax, phiRem);
            } else if (change == 2) {
              r.plusMin = std::min(r.plusMin, phiRem);
              r.plusMax = std::max(r.plusMax, phiRem);
            }
          }
        }
      }
    }
  }
  return e;
}

// Configurations with 1 <= N2 <= P-2, where the paper's tables should hold as printed.
const Config kGeneric[] = {
    {18, 1.0, 0, 1, 2},    // the paper's P, theta_e; 34/66 rpm (Example 5)
    {18, 1.0, 1, 7, 5},    // more than a revolution per sample
    {18, 4.0, 0, 16, 17},  // N2 = P-2, start in the last spacing (wraps through 0 deg)
    {8, 5.0, 0, 3, 1},     // another P and theta_e
    {24, 3.0, 2, 10, 0},
};

const Enumeration& cached(std::size_t i) {
  static std::vector<Enumeration> results = [] {
    std::vector<Enumeration> v;
    for (const Config& c : kGeneric) {
      v.push_back(enumerate(c));
    }
    return v;
  }();
  return results[i];
}

std::string label(const Config& c, int si, int fi) {
  return "P=" + std::to_string(c.p) + " te=" + std::to_string(c.thetaEDeg) + " N1=" + std::to_string(c.n1) +
         " N2=" + std::to_string(c.n2) + " levels=" + std::to_string(c.levels) + " " + t::regionName(t::kStarts[si]) +
         "-" + t::regionName(t::kFinishes[fi]);
}

}  // namespace

TEST(PaperTable4BruteForce, IdealCountsAndImpossiblePairsMatchTable4) {
  for (std::size_t i = 0; i < std::size(kGeneric); ++i) {
    const Enumeration& e = cached(i);
    for (int si = 0; si < 3; ++si) {
      for (int fi = 0; fi < 6; ++fi) {
        const m::ChangeSet paper = t::paperTable4(si, fi);
        EXPECT_EQ(e.pair[si][fi].possible, !paper.empty()) << label(e.config, si, fi);
        EXPECT_EQ(e.pair[si][fi].idealBits, paper.bits) << label(e.config, si, fi);
      }
    }
  }
}

TEST(PaperTable6BruteForce, AchievableChangesMatchTable6) {
  for (std::size_t i = 0; i < std::size(kGeneric); ++i) {
    const Enumeration& e = cached(i);
    for (int si = 0; si < 3; ++si) {
      for (int fi = 0; fi < 6; ++fi) {
        EXPECT_FALSE(e.pair[si][fi].outOfEq20) << label(e.config, si, fi);
        EXPECT_EQ(e.pair[si][fi].bits, t::paperTable6(si, fi).bits) << label(e.config, si, fi);
        EXPECT_EQ(e.pair[si][fi].bits, m::table6Changes(t::kStarts[si], t::kFinishes[fi]).bits)
            << label(e.config, si, fi);
      }
    }
  }
}

// Every Table 8 range, as the infimum and supremum of the phi_rem values where the anomaly
// occurs (to within the grid step), never outside it; and the anomalies occur nowhere else.
TEST(PaperTable8BruteForce, AnomalyPhiRemRangesMatchTable8) {
  for (std::size_t i = 0; i < std::size(kGeneric); ++i) {
    const Enumeration& e = cached(i);
    const double sDeg = m::toDeg(e.spacing);
    for (int si = 0; si < 3; ++si) {
      for (int fi = 0; fi < 6; ++fi) {
        const PairResult& r = e.pair[si][fi];
        const t::Table8Row* row = nullptr;
        const t::Table8Row* rowPlus = nullptr;
        for (const t::Table8Row& tr : t::kPaperTable8) {
          if (static_cast<int>(tr.s) == si && static_cast<int>(tr.f) == fi) {
            (tr.anomaly == -1 ? row : rowPlus) = &tr;
          }
        }
        EXPECT_EQ(r.minusMin != std::numeric_limits<AngleNdeg>::max(), row != nullptr) << label(e.config, si, fi);
        EXPECT_EQ(r.plusMin != std::numeric_limits<AngleNdeg>::max(), rowPlus != nullptr) << label(e.config, si, fi);
        for (const t::Table8Row* tr : {row, rowPlus}) {
          if (tr == nullptr) {
            continue;
          }
          const AngleNdeg lo = m::toNdeg(tr->lo(sDeg, e.config.thetaEDeg));
          const AngleNdeg hi = m::toNdeg(tr->hi(sDeg, e.config.thetaEDeg));
          const AngleNdeg mn = tr->anomaly == -1 ? r.minusMin : r.plusMin;
          const AngleNdeg mx = tr->anomaly == -1 ? r.minusMax : r.plusMax;
          EXPECT_GE(mn, lo) << label(e.config, si, fi);
          EXPECT_LE(mn, lo + e.gridStep) << label(e.config, si, fi);
          EXPECT_LT(mx, hi) << label(e.config, si, fi);  // no closed upper end is reached
          EXPECT_GE(mx, hi - e.gridStep) << label(e.config, si, fi);
          // the lower end phi_rem = 0 is reached (S1-F1, S3-F3); every other lower end is not
          if (lo == 0 && !(si == 2 && fi == 3)) {
            EXPECT_EQ(mn, 0) << label(e.config, si, fi);
          } else {
            EXPECT_GT(mn, lo) << label(e.config, si, fi);
          }
        }
      }
    }
  }
}

// The closed ends of Table 8 decided exactly: sweep phi(n-1) over a whole spacing (0.05 deg
// grid plus the region ends and 1 mdeg either side), hold phi_rem at the end value, and try every
// -theta_e/0/+theta_e pattern of the pulses near the two ends.
//   phi_rem = 2 theta_e:          -1 never occurs (Table 8 prints S3-F4 as "<= 2 theta_e")
//   phi_rem = theta_e:            -1 only from S3 (S3-F4); S1-F1 and S3-F3 end below theta_e
//   phi_rem = 360/P - 2 theta_e:  +2 never occurs (S1-F3 prints "360/P - 2 theta_e <=")
//   phi_rem = 360/P - theta_e:    +2 only from S1-F3; S1-F4 and S3-F6 start above it
//   and 1 mdeg inside each end the anomaly does occur.
namespace {
struct EndProbe {
  bool anomalySeen = false;
  bool seenOutsideAllowed = false;
};
EndProbe probeAtPhiRem(int p, double thetaEDeg, std::int64_t n2, AngleNdeg phiRem, int anomaly,
                       int allowedStart /* -1: none */) {
  const AngleNdeg s = m::kNdegPerRev / p;
  const AngleNdeg te = m::toNdeg(thetaEDeg);
  std::vector<AngleNdeg> starts = gridPoints({0, s, true, false}, m::kNdegPerDeg / 20);
  for (AngleNdeg b : {te, s - te}) {
    for (AngleNdeg d : {-kEps, AngleNdeg{0}, kEps}) {
      starts.push_back(b + d);
    }
  }
  EndProbe out;
  const std::int64_t a = 3;
  for (AngleNdeg ts : starts) {
    const AngleNdeg phi0 = a * s + ts;
    const AngleNdeg phi1 = phi0 + n2 * s + phiRem;
    const std::uint64_t seen = t::countsOverShiftPatterns(phi0, phi1, p, te, t::pulsesNearEnds(phi0, phi1, p, te));
    if (t::hasCount(seen, n2 + anomaly)) {
      out.anomalySeen = true;
      const int si = static_cast<int>(m::classifyStart(m::toDeg(ts), p, thetaEDeg));
      if (si != allowedStart) {
        out.seenOutsideAllowed = true;
      }
    }
  }
  return out;
}
}  // namespace

TEST(PaperTable8BruteForce, ClosedEndsOfTable8AreNotReached) {
  const struct {
    int p;
    double thetaE;
    std::int64_t n2;
  } cases[] = {{18, 1.0, 1}, {18, 1.0, 5}, {8, 5.0, 3}};
  for (const auto& c : cases) {
    const AngleNdeg s = m::kNdegPerRev / c.p;
    const AngleNdeg te = m::toNdeg(c.thetaE);
    // -1 at phi_rem = 2 theta_e: never; just inside: yes.
    EXPECT_FALSE(probeAtPhiRem(c.p, c.thetaE, c.n2, 2 * te, -1, -1).anomalySeen) << c.p;
    EXPECT_TRUE(probeAtPhiRem(c.p, c.thetaE, c.n2, 2 * te - kEps, -1, 2).anomalySeen) << c.p;
    // -1 at phi_rem = theta_e: only with phi(n-1) in S3 (the S3-F4 pair).
    const EndProbe atTe = probeAtPhiRem(c.p, c.thetaE, c.n2, te, -1, 2);
    EXPECT_TRUE(atTe.anomalySeen) << c.p;
    EXPECT_FALSE(atTe.seenOutsideAllowed) << c.p;
    // +2 at phi_rem = 360/P - 2 theta_e: never; just inside: yes.
    EXPECT_FALSE(probeAtPhiRem(c.p, c.thetaE, c.n2, s - 2 * te, 2, -1).anomalySeen) << c.p;
    EXPECT_TRUE(probeAtPhiRem(c.p, c.thetaE, c.n2, s - 2 * te + kEps, 2, 0).anomalySeen) << c.p;
    // +2 at phi_rem = 360/P - theta_e: only with phi(n-1) in S1 (the S1-F3 pair).
    const EndProbe atSte = probeAtPhiRem(c.p, c.thetaE, c.n2, s - te, 2, 0);
    EXPECT_TRUE(atSte.anomalySeen) << c.p;
    EXPECT_FALSE(atSte.seenOutsideAllowed) << c.p;
  }
}

// Finding: Table 6 assumes the pulses at the two ends of the sample are different physical
// pulses. With N2 = 0 the "start" pulse of S1/S3 and the "finish" pulse of F1/F3/F4 are the same
// pulse (the same one, or one revolution later, with the same misplacement), and the -1 entries
// vanish: the sample angle is at least N1 revolutions, so every pulse is counted at least N1
// times. The other entries stay, but S3-F3's +1 then needs a misplacement strictly between
// -theta_e and 0 (the pulse must pass phi(n-1) and stay before phi(n)), so these
// configurations move the pulses in 9 levels (steps of theta_e/4) instead of Table 5's 3.
TEST(PaperTable6BruteForce, NoMinusOneWhenN2IsZero) {
  const Config configs[] = {{18, 1.0, 0, 0, 2, 9}, {18, 1.0, 1, 0, 2, 9}, {8, 5.0, 2, 0, 7, 9}};
  for (const Config& c : configs) {
    const Enumeration e = enumerate(c);
    for (int si = 0; si < 3; ++si) {
      for (int fi = 0; fi < 6; ++fi) {
        m::ChangeSet expected = t::paperTable6(si, fi);
        expected.bits = static_cast<std::uint8_t>(expected.bits & ~m::ChangeSet::of(-1).bits);  // drop -1
        EXPECT_EQ(e.pair[si][fi].bits, expected.bits) << label(c, si, fi);
        EXPECT_FALSE(e.pair[si][fi].outOfEq20) << label(c, si, fi);
      }
    }
  }
}

// With Table 5's three levels only, S3-F3 at N2 = 0 shows just 0: a pulse moved by the full
// -theta_e is already behind phi(n-1) in S3. (Why the test above needs the finer levels.)
TEST(PaperTable6BruteForce, SamePulseAtBothEndsNeedsIntermediateMisplacement) {
  const Enumeration coarse = enumerate({18, 1.0, 0, 0, 2, 3});
  EXPECT_EQ(coarse.pair[2][2].bits, t::setOf({0}).bits);
  const Enumeration coarseLast = enumerate({18, 1.0, 0, 17, 2, 3});
  EXPECT_EQ(coarseLast.pair[2][5].bits, t::setOf({1}).bits);
}

// Finding, mirror image: with N2 = P-1 the +2 entries vanish (S1 pulse a = pulse a+N2+1 of
// F3/F4, S3 pulse a+1 = pulse a+N2+2 of F6): the sample angle is below N1+1 revolutions, so no
// pulse is counted more than N1+1 times and mcnt <= P(N1+1) = N+1. S3-F6's 0 then needs an
// intermediate misplacement (lost at the start, not regained before phi(n)).
TEST(PaperTable6BruteForce, NoPlusTwoWhenN2IsPMinusOne) {
  const Config configs[] = {{18, 1.0, 0, 17, 2, 9}, {18, 1.0, 1, 17, 0, 9}, {8, 5.0, 0, 7, 3, 9}};
  for (const Config& c : configs) {
    const Enumeration e = enumerate(c);
    for (int si = 0; si < 3; ++si) {
      for (int fi = 0; fi < 6; ++fi) {
        m::ChangeSet expected = t::paperTable6(si, fi);
        expected.bits = static_cast<std::uint8_t>(expected.bits & ~m::ChangeSet::of(2).bits);  // drop +2
        EXPECT_EQ(e.pair[si][fi].bits, expected.bits) << label(c, si, fi);
        EXPECT_FALSE(e.pair[si][fi].outOfEq20) << label(c, si, fi);
      }
    }
  }
}
