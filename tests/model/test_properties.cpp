// Property tests: seeded (SplitMix64, reproducible on any standard library), over random speeds,
// sampling periods, start angles, P = 8..64 and misplacements |d_k| <= theta_e.
//
// Ground truth is the exact forward model on the nanodegree grid; N = PN1+N2 and phi_rem are
// decided in integers from the grid step (model_test_support.hpp: exactDecompose). Positions of
// P that do not divide 360e9 ndeg are rounded to the grid (<= 0.5 ndeg) and offsets too, so the
// bounds below widen theta_e by 1 ndeg ("slack"); nothing else is approximate.
//
// The count band (comment above model::countBand): with pulses at k*360/P + d_k, |d_k| <= theta_e,
// a pulse k is counted in (phi0, phi0 + L] only if k*360/P lies in (phi0 - theta_e, phi0 + L +
// theta_e], and always if it lies in (phi0 + theta_e, phi0 + L - theta_e]. Counting multiples of
// 360/P in half-open intervals of length L +- 2 theta_e gives, with x = L/(360/P) = mcnt_exact and
// e = 2 theta_e/(360/P):   floor(x - e) <= mcnt <= ceil(x + e)   for every theta_e.
// Write x = N + r (r = phi_rem/(360/P)). If e <= 1 (theta_e <= 180/P) then floor(N + r - e) >=
// N - 1 and ceil(N + r + e) <= N + 2: eq 20. N-1 needs r - e < 0 (phi_rem < 2 theta_e), N+2 needs
// r + e > 1 (phi_rem > 360/P - 2 theta_e): Table 8, with strict ends. If e > 1 the same band
// reaches N-2 (for r < e - 1) and N+3 (for r > 2 - e), and those counts really occur (tests
// Eq20Precondition*).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "model_test_support.hpp"
#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"

namespace m = rwtacho::model;
namespace t = rwtacho::model::test;
using m::AngleNdeg;

namespace {

constexpr double kSlackDeg = 1e-9;  // 1 ndeg: grid rounding of positions and offsets

struct Case {
  int p = 0;
  double ts = 0.0;
  double thetaEDeg = 0.0;
  std::vector<double> offsets;
  double startDeg = 0.0;
  double rpm = 0.0;
  AngleNdeg step = 0;  // exactly what forwardCounts uses
};

// A speed that is uniform in 40% of the cases and otherwise just above a whole number of
// spacings (where -1 can occur) or just below one (where +2 can occur); 15% of the near-whole
// cases put N2 at 0 or P-1, where the findings of test_region_bruteforce.cpp apply.
double pickSpacings(t::Rng& rng, int p, double e) {
  const double zone = std::min(1.0, 1.2 * e + 0.02);
  std::int64_t n = rng.integer(0, 3 * p);
  if (rng.chance(0.15)) {
    n = p * rng.integer(0, 3) + (rng.chance(0.5) ? 0 : p - 1);
  }
  const double kind = rng.unit();
  if (kind < 0.4) {
    return rng.uniform(0.0, 3.0 * p + 1.0);
  }
  if (kind < 0.7) {
    return static_cast<double>(n) + rng.uniform(0.0, zone);
  }
  return static_cast<double>(n) + 1.0 - rng.uniform(0.0, zone) * (1.0 - 1e-12);
}

Case makeCase(t::Rng& rng, double thetaEDeg) {
  Case c;
  c.p = static_cast<int>(rng.integer(8, 64));
  c.ts = rng.uniform(0.05, 0.25);
  c.thetaEDeg = thetaEDeg;
  c.offsets = t::randomOffsets(rng, c.p, thetaEDeg);
  c.startDeg = rng.uniform(0.0, 360.0);
  const double x = pickSpacings(rng, c.p, m::misplacementInSpacings(thetaEDeg, c.p));
  c.rpm = x * m::pulseSpacingDeg(c.p) / (6.0 * c.ts);
  c.step = m::toNdeg(c.rpm * 6.0 * c.ts);
  return c;
}

std::vector<std::int64_t> run(const Case& c, const m::PulseGeometry& g, std::size_t samples) {
  std::vector<std::int64_t> out(samples);
  m::forwardCounts(g, c.startDeg, c.rpm, c.ts, out.data(), samples);
  return out;
}

double exactCountOf(AngleNdeg step, int p) {
  return static_cast<double>(step * p) / static_cast<double>(m::kNdegPerRev);
}
double realRpmOf(AngleNdeg step, double ts) { return m::toDeg(step) / (6.0 * ts); }

constexpr int kCases = 1500;
constexpr std::size_t kSamples = 48;

}  // namespace

// Every count lies in floor(x - e) .. ceil(x + e), for theta_e up to twice 180/P (beyond the
// precondition of eq 20 as well), and eq 30 holds: |w_real - w_M| <= w_M,1CNT + w_e.
TEST(Properties, EveryCountLiesInTheCountBandAndEq30Holds) {
  t::Rng rng(0x5eed0001);
  for (int i = 0; i < kCases; ++i) {
    t::Rng sub(rng.next());
    Case c = makeCase(sub, 0.0);
    c.thetaEDeg = sub.uniform(0.0, 2.0 * m::maxThetaEForEq20Deg(c.p));
    c.offsets = t::randomOffsets(sub, c.p, c.thetaEDeg);
    const m::PulseGeometry g = t::geometryFromOffsets(c.offsets);
    const double x = exactCountOf(c.step, c.p);
    const double e = m::misplacementInSpacings(c.thetaEDeg + kSlackDeg, c.p);
    const m::CountRange band = m::countBand(x, e);
    const double wReal = realRpmOf(c.step, c.ts);
    for (std::int64_t cnt : run(c, g, kSamples)) {
      ASSERT_TRUE(band.contains(cnt)) << "case " << i << ": P " << c.p << " x " << x << " e " << e << " count " << cnt;
      const m::SpeedBounds b = m::speedBoundsNonuniform(m::measuredRpm(static_cast<double>(cnt), c.p, c.ts), c.p, c.ts,
                                                        c.thetaEDeg + kSlackDeg);
      ASSERT_GE(wReal, b.lo - 1e-9) << "case " << i;
      ASSERT_LE(wReal, b.hi + 1e-9) << "case " << i;
    }
  }
}

// theta_e <= 180/P (10% of the cases exactly at 180/P): eq 20 holds; -1 only for phi_rem <
// 2 theta_e and never when N2 = 0; +2 only for phi_rem > 360/P - 2 theta_e and never when
// N2 = P-1 (Table 8 with strict ends, test_region_bruteforce.cpp); the speed lies in the
// eq 22 / eq 26 ranges and the error in the eq 25 / eq 29 bands; eq 21 holds.
TEST(Properties, Eq20AndTable8HoldWhenThetaEIsAtMostHalfASpacing) {
  t::Rng rng(0x5eed0002);
  int minusOnes = 0;
  int plusTwos = 0;
  int guardedN2Zero = 0;  // samples with N2 = 0 and phi_rem < 2 theta_e: -1 "would" be possible
  int guardedN2Last = 0;  // samples with N2 = P-1 and phi_rem > 360/P - 2 theta_e
  for (int i = 0; i < kCases; ++i) {
    t::Rng sub(rng.next());
    Case c = makeCase(sub, 0.0);
    const double limit = m::maxThetaEForEq20Deg(c.p);
    c.thetaEDeg = sub.chance(0.1) ? limit : sub.uniform(0.0, limit);
    c.offsets = t::randomOffsets(sub, c.p, c.thetaEDeg);
    const m::PulseGeometry g = t::geometryFromOffsets(c.offsets);
    const t::ExactDecomposition d = t::exactDecompose(c.step, c.p);
    const AngleNdeg te = m::toNdeg(c.thetaEDeg) + 1;                    // + slack
    const bool remSmall = d.remTimesP < 2 * te * c.p;                   // phi_rem < 2 theta_e
    const bool remLarge = d.remTimesP > m::kNdegPerRev - 2 * te * c.p;  // phi_rem > 360/P - 2 theta_e
    const double wReal = realRpmOf(c.step, c.ts);
    const double slackRpm = 1e-6;
    const m::CountRange eq20 = m::nonuniformCountRange(c.rpm, c.p, c.ts);
    for (std::int64_t cnt : run(c, g, kSamples)) {
      ASSERT_GE(cnt, d.nominal - 1) << "case " << i;
      ASSERT_LE(cnt, d.nominal + 2) << "case " << i;
      ASSERT_TRUE(eq20.contains(cnt)) << "case " << i;
      const double wM = m::measuredRpm(static_cast<double>(cnt), c.p, c.ts);
      const m::SpeedBounds coarse = m::speedBoundsNonuniformCoarse(wM, c.p, c.ts);  // eq 21
      ASSERT_TRUE(wReal >= coarse.lo - slackRpm && wReal <= coarse.hi + slackRpm) << "case " << i;
      if (cnt == d.nominal - 1) {
        ++minusOnes;
        ASSERT_TRUE(remSmall) << "case " << i << ": -1 with phi_rem " << d.phiRemDeg(c.p);
        ASSERT_NE(d.n2, 0) << "case " << i;
        const m::SpeedBounds r = m::minusOneSpeedRange(d.nominal, c.p, c.ts, c.thetaEDeg + kSlackDeg);  // eq 22
        ASSERT_TRUE(wReal >= r.lo - slackRpm && wReal <= r.hi + slackRpm) << "case " << i;
        const m::SpeedBounds band = m::minusOneErrorBand(c.p, c.ts, c.thetaEDeg + kSlackDeg);  // eq 25
        ASSERT_TRUE(wReal - wM >= band.lo - slackRpm && wReal - wM <= band.hi + slackRpm) << "case " << i;
      }
      if (cnt == d.nominal + 2) {
        ++plusTwos;
        ASSERT_TRUE(remLarge) << "case " << i << ": +2 with phi_rem " << d.phiRemDeg(c.p);
        ASSERT_NE(d.n2, c.p - 1) << "case " << i;
        const m::SpeedBounds r = m::plusTwoSpeedRange(d.nominal, c.p, c.ts, c.thetaEDeg + kSlackDeg);  // eq 26
        ASSERT_TRUE(wReal >= r.lo - slackRpm && wReal <= r.hi + slackRpm) << "case " << i;
        const m::SpeedBounds band = m::plusTwoErrorBand(c.p, c.ts, c.thetaEDeg + kSlackDeg);  // eq 29
        ASSERT_TRUE(wReal - wM >= band.lo - slackRpm && wReal - wM <= band.hi + slackRpm) << "case " << i;
      }
      guardedN2Zero += (d.n2 == 0 && remSmall) ? 1 : 0;
      guardedN2Last += (d.n2 == c.p - 1 && remLarge) ? 1 : 0;
    }
  }
  // not vacuous: the anomalies and the guarded cases did occur
  EXPECT_GT(minusOnes, 500);
  EXPECT_GT(plusTwos, 500);
  EXPECT_GT(guardedN2Zero, 500);
  EXPECT_GT(guardedN2Last, 500);
}

// The precondition theta_e <= 180/P is tight. For theta_e = (180/P)(1 + 2 delta/s) the two
// constructions of the derivation (s = 360/P, delta = s/20):
//  N+3 (N = 1): pulse 2 moved +theta_e, pulse 5 moved -theta_e; L = 2s - delta; phi(n-1) =
//               2.5 s + delta/2: the four pulses 2..5 all lie in (phi(n-1), phi(n-1) + L].
//  N-2 (N = 2): pulse 3 moved -theta_e, pulse 4 moved +theta_e; L = 2s + delta; phi(n-1) =
//               2.5 s - delta/2: the gap of 2s + 2 delta between them holds the whole interval.
// At theta_e = 180/P exactly the moved pulses land exactly on the window's ends, just outside
// it, and both constructions count 2 (N+1 and N).
TEST(Properties, Eq20PreconditionIsTightConstructed) {
  for (int p : {8, 12, 18, 30, 64}) {
    const AngleNdeg s = m::kNdegPerRev / p;
    const AngleNdeg delta = s / 20;
    for (bool beyond : {true, false}) {
      const AngleNdeg te = s / 2 + (beyond ? delta : 0);
      {
        std::vector<double> d(static_cast<std::size_t>(p), 0.0);
        d[2] = m::toDeg(te);
        d[5] = -m::toDeg(te);
        const m::PulseGeometry g = t::geometryFromOffsets(d);
        const AngleNdeg phi0 = 2 * s + s / 2 + delta / 2;
        const AngleNdeg len = 2 * s - delta;
        const std::int64_t cnt = g.countBetween(phi0, phi0 + len);
        EXPECT_EQ(cnt, beyond ? 4 : 2) << "P " << p;
        EXPECT_TRUE(m::countBand(exactCountOf(len, p), m::misplacementInSpacings(m::toDeg(te), p)).contains(cnt));
        // the same through forwardCounts at the corresponding speed
        const double ts = 0.1;
        std::int64_t viaSpeed = 0;
        m::forwardCounts(g, m::toDeg(phi0), realRpmOf(len, ts), ts, &viaSpeed, 1);
        EXPECT_EQ(viaSpeed, cnt) << "P " << p;
      }
      {
        std::vector<double> d(static_cast<std::size_t>(p), 0.0);
        d[3] = -m::toDeg(te);
        d[4] = m::toDeg(te);
        const m::PulseGeometry g = t::geometryFromOffsets(d);
        const AngleNdeg phi0 = 2 * s + s / 2 - delta / 2;
        const AngleNdeg len = 2 * s + delta;
        const std::int64_t cnt = g.countBetween(phi0, phi0 + len);
        EXPECT_EQ(cnt, beyond ? 0 : 2) << "P " << p;
        EXPECT_TRUE(m::countBand(exactCountOf(len, p), m::misplacementInSpacings(m::toDeg(te), p)).contains(cnt));
      }
    }
  }
}

// The same found by search: theta_e 2-30% above 180/P, every pulse at +-theta_e (random signs),
// speeds near the zones r > 2 - e and r < e - 1. Counts N+3 and N-2 occur, and still lie in the
// count band.
TEST(Properties, Eq20PreconditionIsTightSearched) {
  t::Rng rng(0x5eed0003);
  int plusThrees = 0;
  int minusTwos = 0;
  for (int i = 0; i < 3000; ++i) {
    const int p = static_cast<int>(rng.integer(8, 64));
    const double thetaE = m::maxThetaEForEq20Deg(p) * rng.uniform(1.02, 1.3);
    const double e = m::misplacementInSpacings(thetaE, p);
    std::vector<double> d(static_cast<std::size_t>(p));
    for (double& v : d) {
      v = rng.chance(0.5) ? thetaE : -thetaE;
    }
    const m::PulseGeometry g = t::geometryFromOffsets(d);
    const double ts = 0.1;
    const std::int64_t n = rng.integer(1, 2 * p);
    const double r = rng.chance(0.5) ? 1.0 - rng.uniform(0.0, e - 1.0) : rng.uniform(0.0, e - 1.0);
    const double rpm = (static_cast<double>(n) + r) * m::pulseSpacingDeg(p) / (6.0 * ts);
    const AngleNdeg step = m::toNdeg(rpm * 6.0 * ts);
    const t::ExactDecomposition xd = t::exactDecompose(step, p);
    std::vector<std::int64_t> c(64);
    m::forwardCounts(g, rng.uniform(0.0, 360.0), rpm, ts, c.data(), c.size());
    const m::CountRange band = m::countBand(exactCountOf(step, p), m::misplacementInSpacings(thetaE + kSlackDeg, p));
    for (std::int64_t v : c) {
      ASSERT_TRUE(band.contains(v)) << "case " << i;
      plusThrees += v == xd.nominal + 3 ? 1 : 0;
      minusTwos += v == xd.nominal - 2 ? 1 : 0;
    }
  }
  EXPECT_GT(plusThrees, 0);
  EXPECT_GT(minusTwos, 0);
}

// eq 8: for an ideal tacho the long-run fraction of N+1 counts is phi_rem / (360/P); over M
// samples the number of N+1 counts is within one of M * phi_rem/(360/P) (the M counts sum to one
// count over M sample angles, which is within one of its exact value). Also eq 1 (decompose)
// agrees with the exact grid decomposition, and every count is N or N+1 (eq 6, eq 10).
TEST(Properties, Eq8LongRunFractionOfNPlusOneForAnIdealTacho) {
  t::Rng rng(0x5eed0004);
  constexpr std::size_t kM = 2000;
  for (int i = 0; i < 300; ++i) {
    const int p = static_cast<int>(rng.integer(8, 64));
    const double ts = rng.uniform(0.05, 0.25);
    const double rpm = rng.uniform(0.0, 3000.0);
    const AngleNdeg step = m::toNdeg(rpm * 6.0 * ts);
    const t::ExactDecomposition xd = t::exactDecompose(step, p);
    const m::Decomposition d = m::decompose(rpm, p, ts);
    ASSERT_EQ(d.n1, xd.n1) << "case " << i;
    ASSERT_EQ(d.n2, xd.n2) << "case " << i;
    ASSERT_NEAR(d.phiRemDeg, xd.phiRemDeg(p), 1e-6) << "case " << i;
    std::vector<std::int64_t> c(kM);
    m::forwardCounts(m::PulseGeometry::ideal(p), rng.uniform(0.0, 360.0), rpm, ts, c.data(), kM);
    std::size_t plusOnes = 0;
    for (std::int64_t v : c) {
      ASSERT_TRUE(v == xd.nominal || v == xd.nominal + 1) << "case " << i;
      plusOnes += v == xd.nominal + 1 ? 1 : 0;
    }
    EXPECT_LT(std::fabs(static_cast<double>(plusOnes) / kM - m::fractionOfNPlus1(d.phiRemDeg, p)), 1.0 / kM + 1e-9)
        << "case " << i;
  }
}

// eq 12 for every sample of an ideal tacho: w_M - w_M,1CNT <= w_real <= w_M + w_M,1CNT.
TEST(Properties, Eq12BoundHoldsForEverySampleOfAnIdealTacho) {
  t::Rng rng(0x5eed0005);
  for (int i = 0; i < kCases; ++i) {
    Case c = makeCase(rng, 0.0);
    const double wReal = realRpmOf(c.step, c.ts);
    for (std::int64_t cnt : run(c, m::PulseGeometry::ideal(c.p), kSamples)) {
      const m::SpeedBounds b = m::speedBoundsIdeal(m::measuredRpm(static_cast<double>(cnt), c.p, c.ts), c.p, c.ts);
      ASSERT_GE(wReal, b.lo - 1e-9) << "case " << i;
      ASSERT_LE(wReal, b.hi + 1e-9) << "case " << i;
    }
  }
}

// Eqs 6/7 (idealCount, phi(0) = 0) agree with the exact forward model for ideal pulses:
// (a) random speeds, any P; (b) speeds that are a rational number of spacings per sample, exact
// on the grid, so that pulses land exactly on phi(n) every few samples (the ties the tables are
// made of) and the rpm is a rounded double.
TEST(Properties, ForwardModelAgreesWithEqs6And7ForIdealPulses) {
  t::Rng rng(0x5eed0006);
  constexpr std::size_t kN = 100;
  for (int i = 0; i < 600; ++i) {
    const int p = static_cast<int>(rng.integer(8, 64));
    const double ts = rng.uniform(0.05, 0.25);
    const double rpm = rng.uniform(0.0, 3000.0);
    std::vector<std::int64_t> c(kN);
    m::forwardCounts(m::PulseGeometry::ideal(p), 0.0, rpm, ts, c.data(), kN);
    for (std::size_t n = 1; n <= kN; ++n) {
      ASSERT_EQ(m::idealCount(rpm, p, ts, static_cast<std::int64_t>(n)), c[n - 1])
          << "random case " << i << ": P " << p << " rpm " << rpm << " n " << n;
    }
  }
  const std::vector<int> ps = t::gridExactPulseCounts();
  int ties = 0;
  for (int i = 0; i < 600; ++i) {
    const int p = ps[static_cast<std::size_t>(rng.integer(0, static_cast<std::int64_t>(ps.size()) - 1))];
    const AngleNdeg s = m::kNdegPerRev / p;
    std::int64_t q = 0;
    std::int64_t num = 0;
    do {
      q = rng.integer(1, 40);
      num = rng.integer(0, 4 * q * p);  // up to 4 revolutions per sample
    } while ((s * num) % q != 0);
    const AngleNdeg step = s * num / q;
    const double ts = rng.chance(0.5) ? 0.1 : rng.uniform(0.05, 0.25);
    const double rpm = m::toDeg(step) / (6.0 * ts);  // usually not exact in double
    ASSERT_EQ(m::toNdeg(rpm * 6.0 * ts), step);
    std::vector<std::int64_t> c(kN);
    m::forwardCounts(m::PulseGeometry::ideal(p), 0.0, rpm, ts, c.data(), kN);
    for (std::size_t n = 1; n <= kN; ++n) {
      ASSERT_EQ(m::idealCount(rpm, p, ts, static_cast<std::int64_t>(n)), c[n - 1])
          << "tie case " << i << ": P " << p << " step " << num << "/" << q << " spacings, n " << n;
      ties += (static_cast<std::int64_t>(n) * step) % s == 0 ? 1 : 0;
    }
  }
  EXPECT_GT(ties, 5000);  // a pulse exactly on phi(n) in many samples
}

// Table 6 with every pulse misplaced (continuous |d_k| < 180/P, not only the three columns of
// Table 5): the change of each sample, relative to PN1+N2, is one of Table 6's changes for the
// region pair of its start and end angle (eqs 3, 5, 17-19).
TEST(Properties, MisplacedCountChangesStayInTheirTable6Set) {
  t::Rng rng(0x5eed0007);
  int samples = 0;
  for (int i = 0; i < kCases; ++i) {
    t::Rng sub(rng.next());
    Case c = makeCase(sub, 0.0);
    c.thetaEDeg = sub.uniform(0.0, 0.98 * m::maxThetaEForEq20Deg(c.p));
    c.offsets = t::randomOffsets(sub, c.p, c.thetaEDeg);
    const m::PulseGeometry g = t::geometryFromOffsets(c.offsets);
    const t::ExactDecomposition d = t::exactDecompose(c.step, c.p);
    const std::vector<std::int64_t> cnt = run(c, g, kSamples);
    const AngleNdeg start = m::toNdeg(c.startDeg);
    for (std::size_t n = 1; n <= cnt.size(); ++n) {
      const AngleNdeg phiPrev = m::floorMod(start + static_cast<AngleNdeg>(n - 1) * c.step, m::kNdegPerRev);
      const double thetaS = m::thetaStartDeg(m::toDeg(phiPrev), c.p);
      const m::StartRegion sr = m::classifyStart(thetaS, c.p, c.thetaEDeg);
      const m::FinishRegion fr = m::classifyFinish(m::thetaFinishDeg(thetaS, d.phiRemDeg(c.p)), c.p, c.thetaEDeg);
      const auto change = static_cast<int>(cnt[n - 1] - d.nominal);
      ASSERT_TRUE(m::table6Changes(sr, fr).has(change)) << "case " << i << " n " << n << ": " << static_cast<int>(sr)
                                                        << "-" << static_cast<int>(fr) << " change " << change;
      ++samples;
    }
  }
  EXPECT_EQ(samples, kCases * static_cast<int>(kSamples));
}

// Eq 32 and moving averages, the derived statement (docs/model.md):
//  * the average of Navg consecutive counts is one count over the window angle A = Navg*L
//    divided by Navg, so |avg - mcnt_exact| < (1 + e)/Navg for every Navg (ideal: < 1/Navg);
//  * over a window of at least one revolution (eq 32) the misplacement term does not vanish in
//    general: the error exceeds the ideal 1/Navg bound in some windows (found here by search);
//  * it vanishes exactly when A is a whole number of revolutions (next test).
TEST(Properties, MovingAverageErrorIsBelowOnePlusEOverNavg) {
  t::Rng rng(0x5eed0008);
  int fullRevWindows = 0;
  int fullRevAboveIdealBound = 0;
  for (int i = 0; i < 400; ++i) {
    t::Rng sub(rng.next());
    Case c = makeCase(sub, 0.0);
    c.thetaEDeg = sub.uniform(0.0, m::maxThetaEForEq20Deg(c.p));
    c.offsets = t::randomOffsets(sub, c.p, c.thetaEDeg);
    if (c.step == 0) {
      continue;
    }
    const double x = exactCountOf(c.step, c.p);
    const double e = m::misplacementInSpacings(c.thetaEDeg + kSlackDeg, c.p);
    const std::vector<std::int64_t> non = run(c, t::geometryFromOffsets(c.offsets), 240);
    const std::vector<std::int64_t> ideal = run(c, m::PulseGeometry::ideal(c.p), 240);
    const std::int64_t rev = m::samplesForFullRevolution(c.rpm, c.ts);
    for (std::int64_t navg : {std::int64_t{1}, std::int64_t{2}, std::int64_t{5}, rev, rev + 1, 2 * rev + 3}) {
      if (navg < 1 || navg > 120) {
        continue;
      }
      for (std::size_t from = 0; from + static_cast<std::size_t>(navg) <= non.size(); from += 7) {
        std::int64_t sumNon = 0;
        std::int64_t sumIdeal = 0;
        for (std::int64_t k = 0; k < navg; ++k) {
          sumNon += non[from + static_cast<std::size_t>(k)];
          sumIdeal += ideal[from + static_cast<std::size_t>(k)];
        }
        const double errNon = std::fabs(static_cast<double>(sumNon) - static_cast<double>(navg) * x);
        const double errIdeal = std::fabs(static_cast<double>(sumIdeal) - static_cast<double>(navg) * x);
        ASSERT_LT(errNon, 1.0 + e + 1e-9) << "case " << i << " Navg " << navg;
        ASSERT_LT(errIdeal, 1.0 + 1e-9) << "case " << i << " Navg " << navg;
        if (navg >= rev) {
          ++fullRevWindows;
          fullRevAboveIdealBound += errNon > 1.0 + 1e-9 ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(fullRevWindows, 1000);
  EXPECT_GT(fullRevAboveIdealBound, 0);  // eq 32 alone does not restore the ideal bound
}

// A window of exactly K revolutions counts P*K pulses whatever the misplacement (any size, even
// pulses reordered) and wherever it starts: the average is exactly mcnt_exact.
TEST(Properties, WholeRevolutionWindowsAreExactForAnyMisplacement) {
  t::Rng rng(0x5eed0009);
  for (int i = 0; i < 400; ++i) {
    const int p = static_cast<int>(rng.integer(1, 64));
    const double thetaE = rng.chance(0.5) ? rng.uniform(0.0, 180.0 / p) : rng.uniform(0.0, 90.0);
    const m::PulseGeometry g = t::geometryFromOffsets(t::randomOffsets(rng, p, thetaE));
    std::int64_t navg = 0;
    std::int64_t k = 0;
    do {
      navg = rng.integer(1, 150);
      k = rng.integer(1, 3);
    } while ((m::kNdegPerRev * k) % navg != 0);
    const AngleNdeg step = m::kNdegPerRev * k / navg;
    const double ts = 0.1;
    const double rpm = m::toDeg(step) / (6.0 * ts);
    ASSERT_EQ(m::toNdeg(rpm * 6.0 * ts), step);
    std::vector<std::int64_t> c(static_cast<std::size_t>(3 * navg));
    m::forwardCounts(g, rng.uniform(0.0, 360.0), rpm, ts, c.data(), c.size());
    for (std::size_t from = 0; from + static_cast<std::size_t>(navg) <= c.size(); ++from) {
      std::int64_t sum = 0;
      for (std::int64_t j = 0; j < navg; ++j) {
        sum += c[from + static_cast<std::size_t>(j)];
      }
      ASSERT_EQ(sum, p * k) << "case " << i << " Navg " << navg << " K " << k;
    }
  }
}

// Behind the N2 = 0 and N2 = P-1 findings: an interval of K to K+1 revolutions counts between
// P*K and P*(K+1) pulses for any pulse positions at all.
TEST(Properties, WindowOfKToKPlusOneRevolutionsCountsPKToPKPlusP) {
  t::Rng rng(0x5eed000a);
  for (int i = 0; i < 3000; ++i) {
    const int p = static_cast<int>(rng.integer(1, 64));
    const m::PulseGeometry g = t::geometryFromOffsets(t::randomOffsets(rng, p, rng.uniform(0.0, 200.0)));
    const std::int64_t k = rng.integer(0, 4);
    const auto extra = static_cast<AngleNdeg>(rng.integer(0, m::kNdegPerRev - 1));
    const auto phi0 = static_cast<AngleNdeg>(rng.integer(-m::kNdegPerRev, m::kNdegPerRev));
    const std::int64_t cnt = g.countBetween(phi0, phi0 + k * m::kNdegPerRev + extra);
    ASSERT_GE(cnt, p * k) << "case " << i;
    ASSERT_LE(cnt, p * (k + 1)) << "case " << i;
  }
}
