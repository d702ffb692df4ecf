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

/// Points to evaluate f at, and where the values go: f(x[i]) -> value[i], i < n.
struct Points {
  const double* x;
  double* value;
  int n;
};

/// Evaluates f at two groups of points that wait for none of one another (a caller may evaluate
/// the second beside the first, on another thread or a copy of its state). Evaluated one after
/// the other, the first group first and each in order, they are the points in the search's order.
using EvalPair = std::function<void(const Points& first, const Points& second)>;

/// The EvalPair that evaluates f at the first group's points, then the second's, one at a time.
EvalPair oneAtATime(const std::function<double(double)>& f);

/// Coarse grid (n points, uniform in x) then golden refinement around the best grid point:
/// robust to a few local maxima.
Maximum gridThenGolden(const std::function<double(double)>& f, double lo, double hi, int gridPoints, int iterations);

/// gridThenGolden() with the evaluations that wait for none of the others given to `pair`: the
/// grid (its first half, then its second), then the golden search's first two points; the golden
/// steps, each waiting for the one before, go to `f`. The same points as gridThenGolden() and the
/// same maximum (gridThenGolden() is this search with oneAtATime(f)).
Maximum gridThenGolden(const std::function<double(double)>& f, const EvalPair& pair, double lo, double hi,
                       int gridPoints, int iterations);

/// A maximum over log10(x), with a standard error in x (-1 when the curvature is not negative).
struct LogMaximum {
  double x;
  double value;
  double stdError;
};

/// Maximises g(x) over log10(x) in [log10 lo, log10 hi] (gridThenGolden() in log10 x, the
/// evaluations that wait for none of the others given to `pair`, in x), then the standard error
/// from the curvature of g in x (central difference, step 5 % of x; the pair x + h, max(x - h, x / 1000)),
/// where g falls by 0.5 for a log-likelihood. Needs 0 < lo < hi.
LogMaximum maximizeOverLog10(const std::function<double(double)>& g, const EvalPair& pair, double lo, double hi,
                             int gridPoints, int iterations);

}  // namespace rwtacho::numeric
