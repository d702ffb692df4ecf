// The Poisson-binomial distribution on a band (poisson_binomial.hpp).
#include "poisson_binomial.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

namespace rwtacho::analysis {

namespace {
// two doubles: GCC and Clang vector extension, SSE2 on x86-64 (each lane the scalar operation)
typedef double V2 __attribute__((vector_size(16)));
}  // namespace

void poissonBinomialBand(const double* q, int n, int kLo, int kHi, double* out, std::vector<double>& scratch) {
  if (kHi < kLo) {
    return;
  }
  std::fill(out, out + (kHi - kLo + 1), 0.0);
  if (n < 0 || kHi < 0 || kLo > n) {
    return;
  }
  // dp[k] after the first i variables, in two buffers used in turn (the update of one entry then
  // reads only the other, two entries at a time); entries above the band stay 0 (never written),
  // entries below it are left stale: from there no k of the band can be reached with the
  // variables left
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
    const V2 r2 = {ri, ri};
    const V2 q2 = {qi, qi};
    for (; k + 1 <= hi; k += 2) {
      V2 a;
      V2 b;
      std::memcpy(&a, od + k, sizeof a);
      std::memcpy(&b, od + k - 1, sizeof b);
      const V2 v = a * r2 + b * q2;
      std::memcpy(nw + k, &v, sizeof v);
    }
    if (k == hi) {
      nw[k] = od[k] * ri + od[k - 1] * qi;
    }
    std::swap(od, nw);
  }
  for (int k = std::max(kLo, 0); k <= std::min(kHi, n); ++k) {
    out[k - kLo] = od[k];
  }
}

}  // namespace rwtacho::analysis
