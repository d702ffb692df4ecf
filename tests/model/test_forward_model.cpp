// The exact forward model (include/rwtacho/model/forward.hpp): the half-open counting
// convention, the nanodegree grid, geometries and forwardCounts.
#include <cstdint>
#include <gtest/gtest.h>
#include <vector>

#include "model_test_support.hpp"
#include "rwtacho/model/forward.hpp"

namespace m = rwtacho::model;
namespace t = rwtacho::model::test;
using m::kNdegPerDeg;

namespace {
m::AngleNdeg deg(double d) { return m::toNdeg(d); }
}  // namespace

TEST(ForwardModel, PulseOnTheEndOfTheIntervalIsCountedOnTheStartIsNot) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(18);
  EXPECT_EQ(g.countBetween(0, deg(20)), 1);           // (0, 20]: 20 yes, 0 no
  EXPECT_EQ(g.countBetween(0, deg(20) - 1), 0);       // 1 ndeg short of the pulse
  EXPECT_EQ(g.countBetween(-1, deg(20)), 2);          // 1 ndeg before the pulse at 0
  EXPECT_EQ(g.countBetween(deg(20), deg(20)), 0);     // empty interval
  EXPECT_EQ(g.countBetween(deg(0.5), deg(20.5)), 1);  // Example 4
}

TEST(ForwardModel, CumulativeCountsFromRevolutionZero) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(18);
  EXPECT_EQ(g.cumulative(0), 1);
  EXPECT_EQ(g.cumulative(-1), 0);
  EXPECT_EQ(g.cumulative(deg(359.9)), 18);
  EXPECT_EQ(g.cumulative(deg(360)), 19);
  EXPECT_EQ(g.cumulative(-deg(360)), -17);
  EXPECT_EQ(g.cumulative(7 * m::kNdegPerRev + deg(45)), 7 * 18 + 3);
}

TEST(ForwardModel, OneRevolutionCountsEveryPulseOnceFromAnyStart) {
  t::Rng rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const int p = static_cast<int>(rng.integer(1, 64));
    const m::PulseGeometry g = t::geometryFromOffsets(t::randomOffsets(rng, p, rng.uniform(0.0, 90.0)));
    const auto phi0 = static_cast<m::AngleNdeg>(rng.integer(-5 * m::kNdegPerRev, 5 * m::kNdegPerRev));
    EXPECT_EQ(g.countBetween(phi0, phi0 + m::kNdegPerRev), p);
    EXPECT_EQ(g.countBetween(phi0, phi0 + 3 * m::kNdegPerRev), 3 * p);
  }
}

// Reverse rotation is the mirror image in time: the pulses in [phi1, phi0), so that a pulse
// belongs to the sample (t - Ts, t] in which it is crossed, as in forward rotation.
TEST(ForwardModel, ReverseIntervalCountsTheMirroredHalfOpenInterval) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(18);
  EXPECT_EQ(g.countBetween(deg(20.5), deg(0.5)), 1);
  EXPECT_EQ(g.countBetween(deg(20), 0), 1);        // [0, 20): the pulse at 0, not the one at 20
  EXPECT_EQ(g.countBetween(deg(40), deg(-1)), 2);  // [-1, 40): 0 and 20
  EXPECT_EQ(g.countBetween(deg(0), deg(-20)), 1);  // [-20, 0): -20
}

TEST(ForwardModel, ReverseRotationCountsTheMirroredPattern) {
  // -50 rpm from 0: [-30, 0) holds -20; [-60, -30) holds -40 and -60; and so on: the forward
  // pattern 1, 2, 1, 2 of Table 2, mirrored.
  std::int64_t c[4] = {};
  m::forwardCounts(m::PulseGeometry::ideal(18), 0.0, -50.0, 0.1, c, 4);
  EXPECT_EQ(c[0], 1);
  EXPECT_EQ(c[1], 2);
  EXPECT_EQ(c[2], 1);
  EXPECT_EQ(c[3], 2);
}

TEST(ForwardModel, OffsetsWrapAndSortPositions) {
  std::vector<double> d(18, 0.0);
  d[0] = -1.0;   // 359
  d[1] = 25.0;   // 45, past pulse 2 at 40: pulses swap order
  d[17] = 21.0;  // 361 -> 1
  const m::PulseGeometry g = t::geometryFromOffsets(d);
  EXPECT_EQ(g.pulsesPerRev(), 18);
  EXPECT_EQ(g.sortedPosition(0), deg(1));
  EXPECT_EQ(g.sortedPosition(1), deg(40));
  EXPECT_EQ(g.sortedPosition(2), deg(45));
  EXPECT_EQ(g.sortedPosition(17), deg(359));
}

TEST(ForwardModel, GeometryErrorsAreReported) {
  m::PulseGeometry g = m::PulseGeometry::ideal(4);
  const double one[1] = {0.0};
  EXPECT_EQ(m::PulseGeometry::withOffsets(one, 0, g), m::GeometryError::TooFewPulses);
  EXPECT_EQ(m::PulseGeometry::withPositions(one, 0, g), m::GeometryError::TooFewPulses);
  std::vector<double> many(m::kMaxPulses + 1, 0.0);
  EXPECT_EQ(m::PulseGeometry::withOffsets(many.data(), many.size(), g), m::GeometryError::TooManyPulses);
  EXPECT_EQ(m::PulseGeometry::withPositions(many.data(), many.size(), g), m::GeometryError::TooManyPulses);
  EXPECT_EQ(g.pulsesPerRev(), 4);  // unchanged on error
}

TEST(ForwardModel, PositionsReduceModuloOneRevolution) {
  const double pos[] = {370.0, -10.0, 180.0};
  m::PulseGeometry g = m::PulseGeometry::ideal(1);
  ASSERT_EQ(m::PulseGeometry::withPositions(pos, 3, g), m::GeometryError::Ok);
  EXPECT_EQ(g.sortedPosition(0), deg(10));
  EXPECT_EQ(g.sortedPosition(1), deg(180));
  EXPECT_EQ(g.sortedPosition(2), deg(350));
}

TEST(ForwardModel, IdealPositionsRoundToTheNanodegreeGrid) {
  const m::PulseGeometry g = m::PulseGeometry::ideal(7);  // 360/7 is not a whole ndeg
  for (std::size_t k = 0; k < 7; ++k) {
    const std::int64_t exactTimes7 = static_cast<std::int64_t>(k) * m::kNdegPerRev;
    const std::int64_t err = g.sortedPosition(k) * 7 - exactTimes7;
    EXPECT_LE(err, 7 / 2 + 1);
    EXPECT_GE(err, -(7 / 2 + 1));
  }
  EXPECT_EQ(m::PulseGeometry::ideal(18).sortedPosition(1), 20 * kNdegPerDeg);
}

TEST(ForwardModel, DegreeConversionsRoundTrip) {
  EXPECT_EQ(m::toNdeg(1.0), kNdegPerDeg);
  EXPECT_EQ(m::toNdeg(-0.5), -kNdegPerDeg / 2);
  EXPECT_EQ(m::toNdeg(12.345), 12'345'000'000LL);
  EXPECT_DOUBLE_EQ(m::toDeg(-kNdegPerDeg * 3 / 2), -1.5);
  EXPECT_NEAR(m::toDeg(m::toNdeg(1234.56789)), 1234.56789, 1e-9);
  EXPECT_NEAR(m::toDeg(1'000'000 * m::kNdegPerRev + 1), 360e6 + 1e-9, 1e-6);
}

TEST(ForwardModel, PulseAngleIsWhereTheCumulativeCountSteps) {
  const m::PulseGeometry g = t::geometryFromOffsets(t::table10Offsets());
  EXPECT_EQ(g.pulseAngle(0), deg(1));
  EXPECT_EQ(g.pulseAngle(1), deg(19));
  EXPECT_EQ(g.pulseAngle(18), deg(361));
  EXPECT_EQ(g.pulseAngle(-1), deg(-21));
  for (std::int64_t j = -40; j < 40; ++j) {
    EXPECT_EQ(g.cumulative(g.pulseAngle(j)), j + 1) << j;
    EXPECT_EQ(g.cumulative(g.pulseAngle(j) - 1), j) << j;
  }
}

// The counts of consecutive samples telescope: their sum is the count over the whole angle.
// This is why a moving average of Navg counts is one count over Navg sample angles (eq 32).
TEST(ForwardModel, ConsecutiveSampleCountsSumToTheCountOverTheWholeAngle) {
  t::Rng rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const int p = static_cast<int>(rng.integer(8, 64));
    const m::PulseGeometry g = t::geometryFromOffsets(t::randomOffsets(rng, p, 180.0 / p));
    const double start = rng.uniform(-360.0, 360.0);
    const double rpm = rng.uniform(-3000.0, 3000.0);
    const double ts = rng.uniform(0.05, 0.25);
    std::vector<std::int64_t> c(100);
    m::forwardCounts(g, start, rpm, ts, c.data(), c.size());
    const m::AngleNdeg step = m::toNdeg(rpm * 6.0 * ts);
    std::int64_t sum = 0;
    for (std::int64_t v : c) {
      ASSERT_GE(v, 0);
      sum += v;
    }
    EXPECT_EQ(sum, g.countBetween(m::toNdeg(start), m::toNdeg(start) + 100 * step)) << trial;
  }
}

// The step is rounded to the grid once, so phi(n) does not drift: a million samples at 50 rpm
// count exactly 1.5 per sample.
TEST(ForwardModel, LongRunDoesNotDrift) {
  std::vector<std::int64_t> c(1'000'000);
  m::forwardCounts(m::PulseGeometry::ideal(18), 0.0, 50.0, 0.1, c.data(), c.size());
  std::int64_t sum = 0;
  for (std::int64_t v : c) {
    sum += v;
  }
  EXPECT_EQ(sum, 1'500'000);
  EXPECT_EQ(c[999'998], 1);
  EXPECT_EQ(c[999'999], 2);
}
