#include "rwtacho/numeric/optimize.hpp"

#include <algorithm>
#include <cmath>

namespace rwtacho::numeric {

Maximum goldenMaximize(const std::function<double(double)>& f, double lo, double hi, int iterations) {
  constexpr double kInvPhi = 0.6180339887498949;
  double a = lo;
  double b = hi;
  double c = b - kInvPhi * (b - a);
  double d = a + kInvPhi * (b - a);
  double fc = f(c);
  double fd = f(d);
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
