// The steps of the structure fit (src/analysis/structure_steps.cpp) and the nonuniformity's
// placement it calls (src/effects/nonuniformity.cpp), each against an independent calculation:
// brackets against pulse positions written out by hand, the hinge fit against the brackets it
// must satisfy, the offsets against a brute-force minimum and a known wheel.
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "debounce.hpp"
#include "engine_fixture.hpp"
#include "nonuniformity.hpp"
#include "structure_steps.hpp"

namespace an = rwtacho::analysis;

namespace {

constexpr int kP = 6;
const std::vector<double> kOffsets{0.12, -0.2, 0.05, 0.31, -0.08, 0.0};

/// Pulse j's position, written out: j + d_(j mod P).
double pulseAt(std::int64_t j) {
  return static_cast<double>(j) + kOffsets[static_cast<std::size_t>(((j % kP) + kP) % kP)];
}

/// The number of the last pulse at or below u, by walking down from above.
std::int64_t lastPulseAt(double u) {
  auto j = static_cast<std::int64_t>(std::floor(u)) + 2;
  while (pulseAt(j) > u) {
    --j;
  }
  return j;
}

/// The squared violations that offsetFromBrackets() minimises when its brackets are inconsistent.
double squaredViolation(double x, const std::vector<double>& up, const std::vector<double>& dn) {
  double f = 0.0;
  for (double v : up) {
    f += x > v ? (x - v) * (x - v) : 0.0;
  }
  for (double v : dn) {
    f += v > x ? (v - x) * (v - x) : 0.0;
  }
  return f;
}

}  // namespace

TEST(StructureSteps, BracketsArePulsePositionsOfThePathsCountAndTheNext) {
  an::Engine::Impl m = an::test::makeImpl(kP, 0.1, 4);
  std::vector<double> d = kOffsets;
  const an::Geometry g{&d, kP};
  m.path = {-1, 3, 7, 12, 17};
  std::vector<double> lo(5), hi(5);
  an::pathBrackets(m, g, lo, hi);
  const std::vector<double> wantLo{-1.0 + 0.0, 3.0 + 0.31, 7.0 - 0.2, 12.0 + 0.12, 17.0 + 0.0};
  const std::vector<double> wantHi{0.0 + 0.12, 4.0 - 0.08, 8.0 + 0.05, 13.0 - 0.2, 18.0 + 0.12};
  for (std::size_t b = 0; b < 5; ++b) {
    EXPECT_DOUBLE_EQ(lo[b], wantLo[b]) << "boundary " << b;
    EXPECT_DOUBLE_EQ(hi[b], wantHi[b]) << "boundary " << b;
  }
}

TEST(StructureSteps, WithADebounceTheBracketsAreTheAcceptedEdges) {
  an::Engine::Impl m = an::test::makeImpl(kP, 0.1, 4);
  std::vector<double> d = kOffsets;
  const an::Geometry g{&d, kP};
  // the filter accepted pulses 5, 7, 9, 12 (counts 5..8); counts below 5 are pulses as they are,
  // counts past the last accepted edge as if every later pulse were accepted: 9 -> 13, 10 -> 14
  const rwtacho::effects::DeadTimeFilter filter(1e-3, 0.0);
  m.slots.edgeFilter = &filter;
  m.acceptedBase = 5;
  m.accepted = {5, 7, 9, 12};
  m.acceptedBefore.assign(5, 0);
  const std::vector<std::int64_t> counts{3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<std::int64_t> pulses{3, 4, 5, 7, 9, 12, 13, 14};
  for (std::size_t i = 0; i < counts.size(); ++i) {
    EXPECT_EQ(an::pulseOfCount(m, counts[i]), pulses[i]) << "count " << counts[i];
  }
  m.path = {3, 4, 6, 8, 9};
  std::vector<double> lo(5), hi(5);
  an::pathBrackets(m, g, lo, hi);
  const std::vector<std::int64_t> loPulse{3, 4, 7, 12, 13};
  const std::vector<std::int64_t> hiPulse{4, 5, 9, 13, 14};
  for (std::size_t b = 0; b < 5; ++b) {
    EXPECT_DOUBLE_EQ(lo[b], pulseAt(loPulse[b])) << "boundary " << b;
    EXPECT_DOUBLE_EQ(hi[b], pulseAt(hiPulse[b])) << "boundary " << b;
  }
  m.acceptedBefore.clear();  // the filter's walk failed: counts are pulses again
  EXPECT_EQ(an::pulseOfCount(m, 8), 8);
}

TEST(StructureSteps, HingeRowByHand) {
  // inside the bracket shrunk by the coarse margin 0.02: no hinge, the centre
  an::HingeRow r = an::hingeRow(0.5, 0.0, 1.0, false);
  EXPECT_EQ(r.active, 0);
  EXPECT_DOUBLE_EQ(r.target, 0.5);
  EXPECT_DOUBLE_EQ(r.weight, 1.0);
  // 0.01 inside the low end: pulled to lo + 0.02 with full weight
  r = an::hingeRow(0.01, 0.0, 1.0, false);
  EXPECT_EQ(r.active, 1);
  EXPECT_DOUBLE_EQ(r.target, 0.02);
  EXPECT_DOUBLE_EQ(r.weight, 1.0);
  // on the high end (half-open): pulled to hi - 0.02
  r = an::hingeRow(1.0, 0.0, 1.0, false);
  EXPECT_EQ(r.active, 1);
  EXPECT_DOUBLE_EQ(r.target, 0.98);
  // 0.48 below: Huber weight 0.05 / 0.5
  r = an::hingeRow(-0.48, 0.0, 1.0, false);
  EXPECT_DOUBLE_EQ(r.target, 0.02);
  EXPECT_NEAR(r.weight, 0.05 / 0.5, 1e-15);
  // the fine phase: a margin of 1e-5, and a row 0.3 outside is left out
  r = an::hingeRow(0.005, 0.0, 1.0, true);
  EXPECT_EQ(r.active, 0);
  r = an::hingeRow(-0.3, 0.0, 1.0, true);
  EXPECT_EQ(r.active, 1);
  EXPECT_DOUBLE_EQ(r.weight, 0.0);
  // a bracket of 0.04 (pulses 0.04 apart): the margin is a quarter of it, 0.01
  r = an::hingeRow(0.005, 0.0, 0.04, false);
  EXPECT_EQ(r.active, 1);
  EXPECT_DOUBLE_EQ(r.target, 0.01);
}

TEST(StructureSteps, HingeFitPutsEveryBoundaryInsideItsBracket) {
  // a uniform wheel at 3.37 spacings per sample from 0.61: the path is floor(u) at every
  // boundary; the fit of phase and speed starts from the brackets' centres alone
  constexpr std::size_t kN = 50;
  an::Engine::Impl m = an::test::makeImpl(kP, 0.1, kN);
  std::vector<double> d(kP, 0.0);
  const an::Geometry g{&d, kP};
  m.path.resize(kN + 1);
  for (std::size_t b = 0; b <= kN; ++b) {
    m.path[b] = static_cast<std::int64_t>(std::floor(0.61 + 3.37 * static_cast<double>(b)));
  }
  const an::Design design = an::layout(m);
  ASSERT_EQ(design.nCols, 2);
  m.theta.assign(2, 0.0);
  m.haveTheta = false;
  std::vector<double> u(kN + 1, 0.0);
  std::vector<double> speed(kN + 1, 0.0);
  const rwtacho::effects::BasisContext ctx{m.nBoundaries,         m.tB.data(), u.data(), speed.data(),
                                           m.nominalSpeed.data(), m.P,         m.ts};
  const an::DesignRows rows = an::evaluateDesign(m, design, ctx);
  // the rows written out: [1, (t - t_c) / t_s]; both columns' largest |value| is 1
  for (std::size_t b = 0; b <= kN; ++b) {
    ASSERT_EQ(rows.rowStart[b + 1] - rows.rowStart[b], 2U);
    EXPECT_DOUBLE_EQ(rows.colVal[rows.rowStart[b]], 1.0);
    EXPECT_NEAR(rows.colVal[rows.rowStart[b] + 1], (0.1 * static_cast<double>(b) - 2.5) / 2.5, 1e-12);
  }
  EXPECT_DOUBLE_EQ(rows.scale[0], 1.0);
  EXPECT_NEAR(rows.scale[1], 1.0, 1e-12);
  std::vector<double> lo(kN + 1), hi(kN + 1);
  an::pathBrackets(m, g, lo, hi);
  const std::vector<double> start = u;
  ASSERT_TRUE(an::hingeFit(m, design, rows, lo, hi, start, u));
  for (std::size_t b = 0; b <= kN; ++b) {
    EXPECT_LE(lo[b], u[b]) << "boundary " << b;
    EXPECT_LT(u[b], hi[b]) << "boundary " << b;
  }
  // u is the line theta says: phase + speed (t - t_c) / t_s
  for (std::size_t b = 0; b <= kN; ++b) {
    EXPECT_NEAR(u[b], m.theta[0] + m.theta[1] * (0.1 * static_cast<double>(b) - 2.5) / 2.5, 1e-9);
  }
  EXPECT_NEAR(m.theta[1] / 2.5 * 0.1, 3.37, 0.01);  // spacings per sample
}

TEST(StructureSteps, OffsetFromConsistentAndOneSidedBrackets) {
  rwtacho::effects::OffsetEstimate e = rwtacho::effects::offsetFromBrackets({0.3, 0.25}, {-0.1, 0.05});
  EXPECT_TRUE(e.known);
  EXPECT_DOUBLE_EQ(e.value, 0.15);                   // the middle of (0.05, 0.25]
  EXPECT_DOUBLE_EQ(e.error, 0.2 / std::sqrt(12.0));  // a uniform over it
  e = rwtacho::effects::offsetFromBrackets({}, {0.1});
  EXPECT_DOUBLE_EQ(e.value, 0.11);  // 0 is not allowed (d > 0.1): just inside
  EXPECT_DOUBLE_EQ(e.error, 0.5);
  e = rwtacho::effects::offsetFromBrackets({}, {-0.2});
  EXPECT_DOUBLE_EQ(e.value, 0.0);  // the nominal position is allowed
  e = rwtacho::effects::offsetFromBrackets({0.7}, {});
  EXPECT_DOUBLE_EQ(e.value, 0.0);
  e = rwtacho::effects::offsetFromBrackets({-0.6}, {});
  EXPECT_DOUBLE_EQ(e.value, -0.49);  // clamped inside half a spacing
  e = rwtacho::effects::offsetFromBrackets({}, {});
  EXPECT_FALSE(e.known);
  EXPECT_DOUBLE_EQ(e.error, -1.0);
}

TEST(StructureSteps, InconsistentBracketsGiveTheLeastSquaresCompromise) {
  const std::vector<double> up{0.1, 0.2, 0.12};
  const std::vector<double> dn{0.3, 0.15, -0.1};
  const rwtacho::effects::OffsetEstimate e = rwtacho::effects::offsetFromBrackets(up, dn);
  // brute force: the minimum of the squared violations on a grid of 1e-6
  double bestX = 0.0;
  double bestF = INFINITY;
  for (int i = -500000; i <= 500000; ++i) {
    const double x = 1e-6 * i;
    const double f = squaredViolation(x, up, dn);
    if (f < bestF) {
      bestF = f;
      bestX = x;
    }
  }
  EXPECT_NEAR(e.value, bestX, 2e-6);
  // by hand: the gradient (x - 0.1) + (x - 0.12) - (0.3 - x) vanishes at x = 0.52 / 3, inside
  // (0.15, 0.2), where those three are violated; the error is their rms
  EXPECT_NEAR(e.value, 0.52 / 3.0, 1e-9);
  const double x = e.value;
  const double rms = std::sqrt(((x - 0.1) * (x - 0.1) + (x - 0.12) * (x - 0.12) + (0.3 - x) * (0.3 - x)) / 3.0);
  EXPECT_NEAR(e.error, rms, 1e-12);
}

TEST(StructureSteps, PulseOffsetsOfAKnownWheelLieInsideTheirIntervals) {
  // a wheel with kOffsets at 2.713 spacings per sample: the path of its true pulse counts
  // (lastPulseAt) brackets every offset, each inside its fitted interval (half-width sqrt(3) sigma)
  constexpr std::size_t kN = 300;
  an::Engine::Impl m = an::test::makeImpl(kP, 0.1, kN);
  std::vector<double> u(kN + 1);
  m.path.resize(kN + 1);
  for (std::size_t b = 0; b <= kN; ++b) {
    u[b] = 0.43 + 2.713 * static_cast<double>(b);
    m.path[b] = lastPulseAt(u[b]);
  }
  std::vector<double> d(kP, 0.0);
  std::vector<double> err(kP, 0.0);
  rwtacho::effects::IntervalPlacement().fitOffsets(an::pulseBrackets(m, u), d, err);
  for (std::size_t k = 0; k < kP; ++k) {
    ASSERT_GT(err[k], 0.0) << "pulse " << k;
    EXPECT_LE(std::fabs(d[k] - kOffsets[k]), std::sqrt(3.0) * err[k] + 1e-12) << "pulse " << k;
    EXPECT_LT(err[k], 0.02) << "pulse " << k;  // 300 boundaries pin each offset closely
  }
}

TEST(StructureSteps, CentringTheOffsetsMovesTheTrajectoryWithThem) {
  std::vector<double> d{0.1, 0.3, -0.1};
  std::vector<double> u{1.25, 4.5};
  double shift = 0.5;
  an::centreOffsets(d, shift, u);
  // mean 0.1 by hand
  EXPECT_NEAR(d[0], 0.0, 1e-15);
  EXPECT_NEAR(d[1], 0.2, 1e-15);
  EXPECT_NEAR(d[2], -0.2, 1e-15);
  EXPECT_NEAR(shift, 0.4, 1e-15);
  EXPECT_NEAR(u[0], 1.15, 1e-15);
  EXPECT_NEAR(u[1], 4.4, 1e-15);
}

TEST(StructureSteps, PathChangesCountsTheBoundariesThatMoved) {
  EXPECT_EQ(an::pathChanges({1, 2, 3, 4}, {1, 3, 3, 5}), 2U);
  EXPECT_EQ(an::pathChanges({1, 2, 3}, {1, 2, 3}), 0U);
  EXPECT_EQ(an::pathChanges({}, {1, 2, 3}), 3U);  // no earlier path: every boundary is new
}
