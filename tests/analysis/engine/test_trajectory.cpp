// The linear trajectory (src/analysis/trajectory.cpp): the column layout, the design rows, u and
// its speed from the parameters, and the terms' coefficients in and out.
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "engine_fixture.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

/// Two functions of time: t^2 and t^3 (s^2, s^3).
class Poly final : public fx::TrajectoryBasis {
 public:
  int size() const override { return 2; }
  int maxNonZero() const override { return 2; }
  int eval(const fx::BasisContext& ctx, std::size_t n, int* index, double* value) const override {
    const double t = ctx.tSec[n];
    index[0] = 0;
    value[0] = t * t;
    index[1] = 1;
    value[1] = t * t * t;
    return 2;
  }
};

struct Trajectory : ::testing::Test {
  Poly free;
  Poly fixed;
  std::vector<double> freeCoef{0.5, -0.02};
  std::vector<double> fixedCoef{1.5, 0.25};
  an::Engine::Impl m = an::test::makeImpl(18, 0.1, 30);
};

}  // namespace

TEST_F(Trajectory, LayoutIsPhaseSpeedThenEachFreeBasis) {
  an::Design d = an::layout(m);
  EXPECT_EQ(d.nAffine, 2);
  EXPECT_EQ(d.nCols, 2);
  m.hasRef = true;  // the reference fixes the speed: only a phase
  fx::addBasis(m.slots, &fixed, &fixedCoef, true);
  fx::addBasis(m.slots, &free, &freeCoef, false);
  d = an::layout(m);
  EXPECT_EQ(d.nAffine, 1);
  EXPECT_EQ(d.basisOffset, (std::vector<int>{-1, 1}));
  EXPECT_EQ(d.nCols, 3);
  EXPECT_EQ(d.maxNnz, 5);
  m.slots.basesSpanAffine = true;
  EXPECT_EQ(an::layout(m).nAffine, 0);
}

TEST_F(Trajectory, UIsTheSumOfItsColumnsAndTheSpeedItsDifference) {
  fx::addBasis(m.slots, &fixed, &fixedCoef, true);
  fx::addBasis(m.slots, &free, &freeCoef, false);
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    m.refBase[b] = 0.2 * static_cast<double>(b);
  }
  const an::Design d = an::layout(m);
  m.theta.assign(static_cast<std::size_t>(d.nCols), 0.0);
  an::pullCoefficients(m, d);
  EXPECT_EQ(m.theta, (std::vector<double>{0.0, 0.0, 0.5, -0.02}));
  m.theta[0] = 3.25;
  m.theta[1] = 40.0;
  m.uShift = -0.125;
  std::vector<double> u(m.nBoundaries, 0.0);
  std::vector<double> speed(m.nBoundaries, 0.0);
  an::computeTrajectory(m, d, u, speed);
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    const double t = m.tB[b];
    const double want = 0.2 * static_cast<double>(b) - 0.125 + 3.25 + 40.0 * (t - m.tCentre) / m.tScale +
                        (0.5 + 1.5) * t * t + (-0.02 + 0.25) * t * t * t;
    EXPECT_NEAR(u[b], want, 1e-12) << b;
  }
  // central differences inside, one-sided at the ends
  EXPECT_NEAR(speed[0], (u[1] - u[0]) / 0.1, 1e-9);
  EXPECT_NEAR(speed[7], (u[8] - u[6]) / 0.2, 1e-9);
  EXPECT_NEAR(speed[30], (u[30] - u[29]) / 0.1, 1e-9);
  // the fitted values go back to the free basis's term only
  m.theta[2] = 7.0;
  m.theta[3] = 8.0;
  an::pushCoefficients(m, d);
  EXPECT_EQ(freeCoef, (std::vector<double>{7.0, 8.0}));
  EXPECT_EQ(fixedCoef, (std::vector<double>{1.5, 0.25}));
}

TEST_F(Trajectory, DesignRowSplitsFreeColumnsFromTheFixedPart) {
  fx::addBasis(m.slots, &fixed, &fixedCoef, true);
  fx::addBasis(m.slots, &free, &freeCoef, false);
  const an::Design d = an::layout(m);
  std::vector<double> u(m.nBoundaries, 0.0);
  std::vector<double> speed(m.nBoundaries, 0.0);
  const fx::BasisContext ctx{m.nBoundaries, m.tB.data(), u.data(), speed.data(), m.nominalSpeed.data(), m.P, m.ts};
  std::vector<int> idx(static_cast<std::size_t>(d.maxNnz));
  std::vector<double> val(idx.size());
  double fixedPart = 0.0;
  const int n = an::designRow(m, d, ctx, 10, idx.data(), val.data(), &fixedPart);
  ASSERT_EQ(n, 4);
  EXPECT_EQ(idx[0], 0);
  EXPECT_EQ(idx[1], 1);
  EXPECT_EQ(idx[2], 2);
  EXPECT_EQ(idx[3], 3);
  EXPECT_DOUBLE_EQ(val[0], 1.0);
  EXPECT_DOUBLE_EQ(val[1], (1.0 - m.tCentre) / m.tScale);
  EXPECT_DOUBLE_EQ(val[2], 1.0);
  EXPECT_DOUBLE_EQ(fixedPart, 1.5 + 0.25);
}
