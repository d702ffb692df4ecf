// One-dimensional maximisation for the effects' scalar parameters.
#pragma once

#include <functional>

namespace rwtacho::numeric {

struct Maximum {
  double x;
  double value;
};

/// Golden-section search for the maximum of a unimodal f on [lo, hi], `iterations` steps
/// (each shrinks the bracket by 0.618).
Maximum goldenMaximize(const std::function<double(double)>& f, double lo, double hi, int iterations);

/// The two points goldenMaximize() evaluates first on [lo, hi], c < d.
void goldenFirstPoints(double lo, double hi, double& c, double& d);

/// goldenMaximize() given f(c) and f(d) at those two points (goldenFirstPoints()): the same search,
/// for a caller that evaluates the two together.
Maximum goldenMaximizeFrom(const std::function<double(double)>& f, double lo, double hi, double fc, double fd,
                           int iterations);

/// Coarse grid (n points, uniform in x) then golden refinement around the best grid point:
/// robust to a few local maxima.
Maximum gridThenGolden(const std::function<double(double)>& f, double lo, double hi, int gridPoints, int iterations);

}  // namespace rwtacho::numeric
