#include "rwtacho/numeric/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rwtacho::numeric {

namespace {
constexpr double kInvPhi = 0.6180339887498949;
}  // namespace

void goldenFirstPoints(double lo, double hi, double& c, double& d) {
  c = hi - kInvPhi * (hi - lo);
  d = lo + kInvPhi * (hi - lo);
}

Maximum goldenMaximize(const std::function<double(double)>& f, double lo, double hi, int iterations) {
  double c = 0.0;
  double d = 0.0;
  goldenFirstPoints(lo, hi, c, d);
  const double fc = f(c);
  const double fd = f(d);
  return goldenMaximizeFrom(f, lo, hi, fc, fd, iterations);
}

Maximum goldenMaximizeFrom(const std::function<double(double)>& f, double lo, double hi, double fc0, double fd0,
                           int iterations) {
  double a = lo;
  double b = hi;
  double c = 0.0;
  double d = 0.0;
  goldenFirstPoints(lo, hi, c, d);
  double fc = fc0;
  double fd = fd0;
  for (int i = 0; i < iterations; ++i) {
    if (fc >= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - kInvPhi * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + kInvPhi * (b - a);
      fd = f(d);
    }
  }
  return fc >= fd ? Maximum{c, fc} : Maximum{d, fd};
}

EvalPair oneAtATime(const std::function<double(double)>& f) {
  return [&f](const Points& first, const Points& second) {
    for (int i = 0; i < first.n; ++i) {
      first.value[i] = f(first.x[i]);
    }
    for (int i = 0; i < second.n; ++i) {
      second.value[i] = f(second.x[i]);
    }
  };
}

Maximum gridThenGolden(const std::function<double(double)>& f, double lo, double hi, int gridPoints, int iterations) {
  return gridThenGolden(f, oneAtATime(f), lo, hi, gridPoints, iterations);
}

Maximum gridThenGolden(const std::function<double(double)>& f, const EvalPair& pair, double lo, double hi,
                       int gridPoints, int iterations) {
  const int n = std::max(gridPoints, 2);
  const double step = (hi - lo) / (n - 1);
  std::vector<double> gx(static_cast<std::size_t>(n));
  std::vector<double> gv(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    gx[static_cast<std::size_t>(i)] = i == 0 ? lo : lo + step * i;
  }
  const int half = (n + 1) / 2;  // points 0..half-1 first, the rest second
  pair(Points{gx.data(), gv.data(), half}, Points{gx.data() + half, gv.data() + half, n - half});
  Maximum best{gx[0], gv[0]};
  for (int i = 1; i < n; ++i) {
    if (gv[static_cast<std::size_t>(i)] > best.value) {
      best = Maximum{gx[static_cast<std::size_t>(i)], gv[static_cast<std::size_t>(i)]};
    }
  }
  // goldenMaximize() over the best point +- one step, its first two points as a pair
  const double a = std::max(lo, best.x - step);
  const double b = std::min(hi, best.x + step);
  double c = 0.0;
  double d = 0.0;
  goldenFirstPoints(a, b, c, d);
  double fc = 0.0;
  double fd = 0.0;
  pair(Points{&c, &fc, 1}, Points{&d, &fd, 1});
  const Maximum g = goldenMaximizeFrom(f, a, b, fc, fd, iterations);
  return g.value > best.value ? g : best;
}

LogMaximum maximizeOverLog10(const std::function<double(double)>& g, const EvalPair& pair, double lo, double hi,
                             int gridPoints, int iterations) {
  const std::function<double(double)> f = [&g](double lx) { return g(std::pow(10.0, lx)); };
  // the pair in x: each group's log10 x taken to x (the same std::pow(10, lx) as f's)
  const EvalPair pairLog = [&pair](const Points& first, const Points& second) {
    std::vector<double> x(static_cast<std::size_t>(first.n + second.n));
    for (int i = 0; i < first.n; ++i) {
      x[static_cast<std::size_t>(i)] = std::pow(10.0, first.x[i]);
    }
    for (int i = 0; i < second.n; ++i) {
      x[static_cast<std::size_t>(first.n + i)] = std::pow(10.0, second.x[i]);
    }
    pair(Points{x.data(), first.value, first.n}, Points{x.data() + first.n, second.value, second.n});
  };
  const Maximum best = gridThenGolden(f, pairLog, std::log10(lo), std::log10(hi), gridPoints, iterations);
  const double x = std::pow(10.0, best.x);
  // the curvature of g in x (central difference)
  const double h = 0.05 * x;
  double xs[2] = {x + h, std::max(x - h, x * 1e-3)};
  double vs[2] = {0.0, 0.0};
  pair(Points{&xs[0], &vs[0], 1}, Points{&xs[1], &vs[1], 1});
  const double curv = (vs[0] - 2.0 * best.value + vs[1]) / (h * h);
  return LogMaximum{x, best.value, curv < 0.0 ? std::sqrt(-1.0 / curv) : -1.0};
}

}  // namespace rwtacho::numeric
