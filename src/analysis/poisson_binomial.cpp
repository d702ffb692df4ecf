// The Poisson-binomial distribution on a band (poisson_binomial.hpp).
#include "poisson_binomial.hpp"

#include <algorithm>
#include <utility>

namespace rwtacho::analysis {

void poissonBinomialBand(const double* q, int n, int kLo, int kHi, double* out, std::vector<double>& scratch) {
  if (kHi < kLo) {
    return;
  }
  std::fill(out, out + (kHi - kLo + 1), 0.0);
  if (n < 0 || kHi < 0 || kLo > n) {
    return;
  }
  // dp[k] after the first i variables, in two buffers used in turn (the update of one entry then
  // reads only the other); entries above the band stay 0 (never written), entries below it are
  // left stale: from there no k of the band can be reached with the variables left. One entry at a
  // time, the entry below carried in a register: each load reads what one store of the step before
  // wrote (two entries at a time, a load of od[k - 1], od[k] spanned two of the step before's
  // stores, which the CPU cannot forward: 20 % slower on a row of 29 pulses)
  scratch.assign(2 * (static_cast<std::size_t>(n) + 2), 0.0);
  double* od = scratch.data();
  double* nw = od + n + 2;
  od[0] = 1.0;
  for (int i = 0; i < n; ++i) {
    const double qi = q[i];
    const double ri = 1.0 - qi;
    int k = std::max(0, kLo - (n - i - 1));  // the band after variable i
    const int hi = std::min(i + 1, kHi);
    if (k == 0) {
      nw[0] = od[0] * ri;
      k = 1;
    }
    double below = od[k - 1];
    for (; k <= hi; ++k) {
      const double at = od[k];
      nw[k] = at * ri + below * qi;
      below = at;
    }
    std::swap(od, nw);
  }
  for (int k = std::max(kLo, 0); k <= std::min(kHi, n); ++k) {
    out[k - kLo] = od[k];
  }
}

}  // namespace rwtacho::analysis
