// The Poisson-binomial distribution on a band (poisson_binomial.hpp).
#include "poisson_binomial.hpp"

#include <algorithm>

namespace rwtacho::analysis {

void poissonBinomialBand(const double* q, int n, int kLo, int kHi, double* out, std::vector<double>& scratch) {
  if (kHi < kLo) {
    return;
  }
  std::fill(out, out + (kHi - kLo + 1), 0.0);
  if (n < 0 || kHi < 0 || kLo > n) {
    return;
  }
  // dp[k] after the first i variables; entries above the band stay 0 (never written), entries
  // below it are left stale: from there no k of the band can be reached with the variables left
  scratch.assign(static_cast<std::size_t>(n) + 2, 0.0);
  double* dp = scratch.data();
  dp[0] = 1.0;
  for (int i = 0; i < n; ++i) {
    const double qi = q[i];
    const double ri = 1.0 - qi;
    const int lo = std::max(0, kLo - (n - i - 1));  // the band after variable i
    const int hi = std::min(i + 1, kHi);
    // descending, so that dp[k - 1] is still the previous value when dp[k] is updated
    for (int k = hi; k > lo; --k) {
      dp[k] = dp[k] * ri + dp[k - 1] * qi;
    }
    if (lo == 0) {
      dp[0] *= ri;
    } else {
      dp[lo] = dp[lo] * ri + dp[lo - 1] * qi;
    }
  }
  for (int k = std::max(kLo, 0); k <= std::min(kHi, n); ++k) {
    out[k - kLo] = dp[k];
  }
}

}  // namespace rwtacho::analysis
