// The counter: the logged counts unwrapped (a narrow counter) against the trajectory.
#include <algorithm>
#include <cmath>

#include "engine_impl.hpp"

namespace rwtacho::analysis {

void unwrapCounts(Engine::Impl& m, const Observations& obs, const Geometry& g, const std::vector<double>& u,
                  bool haveTrajectory) {
  m.countsEff = obs.counts;
  if (m.slots.counterBits <= 0 || m.slots.counterBits >= 62) {
    return;
  }
  const auto mod = static_cast<double>(std::int64_t{1} << m.slots.counterBits);
  std::int64_t prev = -1;
  for (std::size_t n = 0; n < m.nSamples; ++n) {
    const std::size_t e = m.sampleEnd[n];
    double expect = 0.0;
    if (haveTrajectory) {
      expect = static_cast<double>(g.index(u[e]) - g.index(u[e - 1]));
    } else if (m.hasRef) {
      expect = std::fabs(obs.refRpm[n]) * m.P / 60.0 * m.ts;
    } else {
      expect = prev < 0 ? static_cast<double>(obs.counts[n]) : static_cast<double>(prev);
    }
    const auto c = static_cast<double>(obs.counts[n]);
    const double w = std::round((expect - c) / mod);
    m.countsEff[n] = static_cast<std::int64_t>(c + std::max(0.0, w) * mod);
    prev = m.countsEff[n];
  }
}

}  // namespace rwtacho::analysis
