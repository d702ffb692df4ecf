// numeric::goldenMaximize, gridThenGolden (serial and in pairs) and maximizeOverLog10 on functions with known maxima.
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <vector>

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

namespace {

/// A function with a known maximum (2 at x = 0.3) and a bump at -2 that records where it was evaluated.
struct Recorded {
  std::vector<double> at;
  double operator()(double x) {
    at.push_back(x);
    return std::exp(-(x + 2.0) * (x + 2.0) * 4.0) + 2.0 * std::exp(-(x - 0.3) * (x - 0.3));
  }
};

}  // namespace

// The pair search (the grid's halves and the golden search's first two points given to one
// callback, which may evaluate the second group first or elsewhere) visits the serial search's
// points, in its order when the groups are taken first then second, and returns its maximum bit for bit.
TEST(GridThenGolden, ThePairSearchVisitsTheSerialPointsAndFindsTheSameMaximum) {
  for (int grid : {2, 5, 8, 17}) {
    Recorded serial;
    const nu::Maximum s = nu::gridThenGolden([&](double x) { return serial(x); }, -4.0, 4.0, grid, 30);
    Recorded paired;
    std::vector<double> inOrder;  // the points as the groups give them: first, then second
    int pairs = 0;
    const std::function<double(double)> f = [&](double x) {
      inOrder.push_back(x);
      return paired(x);
    };
    const nu::EvalPair pair = [&](const nu::Points& first, const nu::Points& second) {
      ++pairs;
      for (int i = 0; i < first.n; ++i) {
        inOrder.push_back(first.x[i]);
      }
      for (int i = 0; i < second.n; ++i) {
        inOrder.push_back(second.x[i]);
      }
      // the second group before the first, in reverse: the values must not depend on the order
      for (int i = second.n - 1; i >= 0; --i) {
        second.value[i] = paired(second.x[i]);
      }
      for (int i = first.n - 1; i >= 0; --i) {
        first.value[i] = paired(first.x[i]);
      }
    };
    const nu::Maximum p = nu::gridThenGolden(f, pair, -4.0, 4.0, grid, 30);
    EXPECT_EQ(pairs, 2) << "grid " << grid;  // the grid, then the golden search's first two points
    EXPECT_EQ(inOrder, serial.at) << "grid " << grid;
    EXPECT_EQ(p.x, s.x) << "grid " << grid;
    EXPECT_EQ(p.value, s.value) << "grid " << grid;
    EXPECT_NEAR(s.x, 0.3, 1e-4) << "grid " << grid;
    EXPECT_NEAR(s.value, 2.0, 1e-6) << "grid " << grid;
  }
}

// maximizeOverLog10 on a log-likelihood with a known maximum and curvature: -(x - 0.02)^2 / (2 s^2)
// with s = 0.003 is maximal at x = 0.02, and a central difference is exact on a parabola, so the
// standard error is s. Its pair (the grid, the golden start, the curvature) gives the serial result.
TEST(MaximizeOverLog10, FindsTheMaximumAndTheStandardErrorFromTheCurvature) {
  constexpr double kS = 0.003;
  std::vector<double> serialAt;
  const std::function<double(double)> g = [&](double x) {
    serialAt.push_back(x);
    return -(x - 0.02) * (x - 0.02) / (2.0 * kS * kS);
  };
  const nu::LogMaximum s = nu::maximizeOverLog10(g, nu::oneAtATime(g), 1e-4, 1.0, 8, 30);
  EXPECT_NEAR(s.x, 0.02, 1e-5);
  EXPECT_NEAR(s.stdError, kS, 1e-6);
  EXPECT_EQ(serialAt.size(), 8U + 2U + 30U + 2U);  // grid, golden start, golden steps, curvature
  std::vector<double> pairedAt;
  int pairs = 0;
  const std::function<double(double)> h = [&](double x) {
    pairedAt.push_back(x);
    return -(x - 0.02) * (x - 0.02) / (2.0 * kS * kS);
  };
  const nu::LogMaximum p = nu::maximizeOverLog10(
      h,
      [&](const nu::Points& first, const nu::Points& second) {
        ++pairs;
        nu::oneAtATime(h)(first, second);
      },
      1e-4, 1.0, 8, 30);
  EXPECT_EQ(pairs, 3);
  EXPECT_EQ(pairedAt, serialAt);
  EXPECT_EQ(p.x, s.x);
  EXPECT_EQ(p.value, s.value);
  EXPECT_EQ(p.stdError, s.stdError);
}
