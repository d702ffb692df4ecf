// The edge jitter's row DP alone (poissonBinomialBand): the band of 7 counts of a boundary spread
// by 1.65 pulse spacings (29 pulses, issue 13's jitter case). Not a test: figures in
// docs/analysis.md ("Eleventh round: the million-sample log").
#include <benchmark/benchmark.h>
#include <cmath>
#include <vector>

#include "poisson_binomial.hpp"

static void BM_PoissonBinomialBandRow(benchmark::State& state) {
  const int n = 29;
  std::vector<double> q(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    q[static_cast<std::size_t>(i)] = 0.5 * std::erfc((i - 14 + 0.3) / (1.65 * std::sqrt(2.0)));
  }
  std::vector<double> scratch;
  std::vector<double> out(7);
  int r = 0;
  for (auto _ : state) {
    const int kLo = 12 + (r++ & 1);
    rwtacho::analysis::poissonBinomialBand(q.data(), n, kLo, kLo + 6, out.data(), scratch);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_PoissonBinomialBandRow);

BENCHMARK_MAIN();
