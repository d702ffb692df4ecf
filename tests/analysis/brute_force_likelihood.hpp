// The count log's likelihood by brute-force enumeration, the reference the engine's forward pass
// is checked against on tiny logs: the sum, over every sequence of true pulse indices A_0..A_N
// within kReach of their predictions, of P(A_0) prod_n P(A_n | u_n) P(c_n | A_n - A_(n-1)).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace rwtacho::analysis::test {

constexpr double kFloor = 1e-6;  // EngineOptions' emission and slip floors (docs/analysis.md)
constexpr int kFloorSlips = 3;   // an unexplained slip of one to three pulses either way

inline double logBinomialPmf(std::int64_t m, std::int64_t k, double p) {
  return std::lgamma(m + 1.0) - std::lgamma(k + 1.0) - std::lgamma(m - k + 1.0) + k * std::log(p) +
         (m - k) * std::log1p(-p);
}

/// P(delta | the pulses a+1 .. a+m pass) of a slip channel, with the engine's floors already in.
using SlipProbability = std::function<double(std::int64_t a, std::int64_t m, std::int64_t delta)>;

/// The enumerated probability of `counts` given the boundaries' predicted pulse indices `pred`
/// (one more than the counts): a deterministic emission (A_n = pred_n, anything else the floor)
/// and `slip` for each sample. P(A_0): the engine normalises the first boundary's emission over
/// its window of 2H+1 states; enumerated here over the same reach, the normalisation differs by
/// O(floor), inside the tests' 1e-4 nats.
inline double enumeratedLikelihood(const std::vector<std::int64_t>& pred, const std::vector<std::int64_t>& counts,
                                   const SlipProbability& slip) {
  constexpr int kReach = 5;  // every A_n within 5 pulses of its prediction
  auto emission = [&](std::size_t i, std::int64_t a) { return a == pred[i] ? 1.0 : kFloor; };
  double z0 = 0.0;
  for (int k = -kReach; k <= kReach; ++k) {
    z0 += emission(0, pred[0] + k);
  }
  double total = 0.0;
  std::vector<std::int64_t> a(pred.size());
  std::function<void(std::size_t, double)> walk = [&](std::size_t i, double w) {
    if (i == pred.size()) {
      total += w;
      return;
    }
    for (int k = -kReach; k <= kReach; ++k) {
      a[i] = pred[i] + k;
      double wi = w * emission(i, a[i]);
      if (i == 0) {
        wi /= z0;
      } else {
        const std::int64_t m = a[i] - a[i - 1];
        if (m < 0) {
          continue;
        }
        wi *= slip(a[i - 1], m, m - counts[i - 1]);
      }
      if (wi > 0.0) {
        walk(i + 1, wi);
      }
    }
  };
  walk(0, 1.0);
  return total;
}

}  // namespace rwtacho::analysis::test
