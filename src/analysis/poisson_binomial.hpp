// The Poisson-binomial distribution on a band: P(K = k) for k in kLo..kHi of a sum of independent
// Bernoulli variables, computed only on the entries of the DP that can still reach the band.
#pragma once

#include <vector>

namespace rwtacho::analysis {

/// out[k - kLo] = P(K = k) for k = kLo..kHi, K = X_0 + ... + X_(n-1), X_i ~ Bernoulli(q[i])
/// independent (0 for k < 0 or k > n). The DP over the variables in order, new[k] = old[k] (1 - q)
/// + old[k - 1] q, kept only where k can still reach the band with the variables left: the same
/// products and sums as the full DP, so every value equals the full DP's bit for bit, at a cost of
/// about n (kHi - kLo + 1 + n / 2) instead of n^2 / 2. scratch: reused storage.
void poissonBinomialBand(const double* q, int n, int kLo, int kHi, double* out, std::vector<double>& scratch);

}  // namespace rwtacho::analysis
