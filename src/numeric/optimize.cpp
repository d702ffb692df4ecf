#include "rwtacho/numeric/optimize.hpp"

#include <algorithm>
#include <cmath>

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

Maximum gridThenGolden(const std::function<double(double)>& f, double lo, double hi, int gridPoints, int iterations) {
  const int n = std::max(gridPoints, 2);
  const double step = (hi - lo) / (n - 1);
  Maximum best{lo, f(lo)};
  for (int i = 1; i < n; ++i) {
    const double x = lo + step * i;
    const double v = f(x);
    if (v > best.value) {
      best = Maximum{x, v};
    }
  }
  const Maximum g = goldenMaximize(f, std::max(lo, best.x - step), std::min(hi, best.x + step), iterations);
  return g.value > best.value ? g : best;
}

}  // namespace rwtacho::numeric
