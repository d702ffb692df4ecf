// numeric::goldenMaximize and gridThenGolden on functions with known maxima.
#include <cmath>
#include <gtest/gtest.h>

#include "rwtacho/numeric/optimize.hpp"

namespace nu = rwtacho::numeric;

TEST(GoldenMaximize, FindsTheMaximumOfAParabola) {
  int calls = 0;
  const nu::Maximum m = nu::goldenMaximize(
      [&](double x) {
        ++calls;
        return -(x - 0.3) * (x - 0.3) + 2.0;
      },
      -1.0, 2.0, 40);
  EXPECT_NEAR(m.x, 0.3, 1e-6);
  EXPECT_NEAR(m.value, 2.0, 1e-9);
  EXPECT_LE(calls, 45);  // one evaluation per step, plus the bracket's
}

TEST(GoldenMaximize, BracketShrinksByTheGoldenRatio) {
  // 10 steps leave a bracket of 3 * 0.618^10 = 0.024: the answer is within it
  const nu::Maximum m = nu::goldenMaximize([](double x) { return -std::fabs(x - 1.234); }, 0.0, 3.0, 10);
  EXPECT_NEAR(m.x, 1.234, 0.025);
}

TEST(GridThenGolden, EscapesALocalMaximumThatGoldenAloneFinds) {
  // a small bump at x = -2 and the true maximum at x = 3 (golden on the whole bracket, started
  // at its golden points, can settle on either; the grid sees both)
  auto f = [](double x) {
    return std::exp(-(x + 2.0) * (x + 2.0) * 4.0) + 2.0 * std::exp(-(x - 3.0) * (x - 3.0) * 4.0);
  };
  const nu::Maximum m = nu::gridThenGolden(f, -4.0, 4.0, 17, 30);
  EXPECT_NEAR(m.x, 3.0, 1e-4);
  EXPECT_NEAR(m.value, 2.0, 1e-6);
}

TEST(GridThenGolden, MaximumAtTheBracketEdge) {
  const nu::Maximum m = nu::gridThenGolden([](double x) { return x; }, 0.0, 1.0, 5, 30);
  EXPECT_NEAR(m.x, 1.0, 1e-3);
}
