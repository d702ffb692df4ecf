#include <gtest/gtest.h>

#include "rwtacho/model/equations.hpp"
#include "rwtacho/model/forward.hpp"

namespace m = rwtacho::model;

TEST(Example1, FiftyRpmDecomposesToN2OnePhiRemTen) {
  const m::Decomposition d = m::decompose(50.0, 18, 0.1);
  EXPECT_EQ(d.n1, 0);
  EXPECT_EQ(d.n2, 1);
  EXPECT_NEAR(d.phiRemDeg, 10.0, 1e-9);
}
