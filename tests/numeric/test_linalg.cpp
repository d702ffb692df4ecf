// numeric::NormalEquations: weighted least squares, a rank-deficient design, the proximal term,
// and Cholesky against a known factor.
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "rwtacho/numeric/linalg.hpp"

namespace nu = rwtacho::numeric;

TEST(NormalEquations, ExactLineFitFromSparseRows) {
  // y = 3 - 2 x at x = 0..9, one row each: columns 0 (constant) and 1 (x)
  nu::NormalEquations ne(2);
  for (int i = 0; i < 10; ++i) {
    const int idx[2] = {0, 1};
    const double val[2] = {1.0, static_cast<double>(i)};
    ne.addSparse(idx, val, 2, 1.0, 3.0 - 2.0 * i);
  }
  std::vector<double> x;
  ASSERT_TRUE(ne.solve(x));
  ASSERT_EQ(x.size(), 2U);
  EXPECT_NEAR(x[0], 3.0, 1e-6);
  EXPECT_NEAR(x[1], -2.0, 1e-6);
}

TEST(NormalEquations, WeightsPullTowardTheHeavierRow) {
  // one unknown, two observations 0 and 1 with weights 1 and 3: the weighted mean 0.75
  nu::NormalEquations ne(1);
  const int idx[1] = {0};
  const double one[1] = {1.0};
  ne.addSparse(idx, one, 1, 1.0, 0.0);
  ne.addSparse(idx, one, 1, 3.0, 1.0);
  std::vector<double> x;
  ASSERT_TRUE(ne.solve(x));
  EXPECT_NEAR(x[0], 0.75, 1e-6);
}

TEST(NormalEquations, RankDeficientDesignStillSolvesAndFitsTheData) {
  // columns 0 and 1 identical: any split of the sum fits; the fit itself must be right
  nu::NormalEquations ne(2);
  for (int i = 0; i < 5; ++i) {
    const int idx[2] = {0, 1};
    const double val[2] = {1.0, 1.0};
    ne.addSparse(idx, val, 2, 1.0, 4.0);
  }
  std::vector<double> x;
  ASSERT_TRUE(ne.solve(x));
  EXPECT_NEAR(x[0] + x[1], 4.0, 1e-3);
}

TEST(NormalEquations, ProximalTermHoldsAFreeParameter) {
  // column 1 is never touched by a row: the proximal term keeps it at its x0
  nu::NormalEquations ne(2);
  const int idx[1] = {0};
  const double one[1] = {1.0};
  ne.addSparse(idx, one, 1, 1.0, 2.0);
  ne.addProximal({0.0, 5.0}, 1.0);
  std::vector<double> x;
  ASSERT_TRUE(ne.solve(x));
  EXPECT_NEAR(x[0], 1.0, 1e-6);  // halfway between the row (2) and the pull (0), equal weights
  EXPECT_NEAR(x[1], 5.0, 1e-6);
}

TEST(NormalEquations, SystemWithoutRowsIsReportedNotSolved) {
  nu::NormalEquations ne(2);
  std::vector<double> x;
  EXPECT_FALSE(ne.solve(x));
}

TEST(NormalEquations, InverseDiagonalOfADiagonalSystem) {
  nu::NormalEquations ne(2);
  const int i0[1] = {0};
  const int i1[1] = {1};
  const double one[1] = {1.0};
  ne.addSparse(i0, one, 1, 4.0, 0.0);
  ne.addSparse(i1, one, 1, 0.5, 0.0);
  std::vector<double> d;
  ASSERT_TRUE(ne.inverseDiagonal(d));
  EXPECT_NEAR(d[0], 0.25, 1e-6);
  EXPECT_NEAR(d[1], 2.0, 1e-5);
}

TEST(Cholesky, FactorsAndSolvesAKnownMatrix) {
  // A = L L^T with L = [[2, 0], [1, 3]]: A = [[4, 2], [2, 10]]
  std::vector<double> a{4.0, 2.0, 2.0, 10.0};
  ASSERT_TRUE(nu::choleskyFactor(a, 2));
  EXPECT_NEAR(a[0], 2.0, 1e-12);
  EXPECT_NEAR(a[2], 1.0, 1e-12);
  EXPECT_NEAR(a[3], 3.0, 1e-12);
  std::vector<double> x{8.0, 22.0};  // A * (1, 2)
  nu::choleskySolve(a, 2, x);
  EXPECT_NEAR(x[0], 1.0, 1e-12);
  EXPECT_NEAR(x[1], 2.0, 1e-12);
}

TEST(Cholesky, RejectsAnIndefiniteMatrix) {
  std::vector<double> a{1.0, 2.0, 2.0, 1.0};
  EXPECT_FALSE(nu::choleskyFactor(a, 2));
}
