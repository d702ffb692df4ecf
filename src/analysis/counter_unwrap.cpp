// The counter: the logged counts unwrapped against the trajectory by the model's counter.
#include <cmath>

#include "engine_impl.hpp"

namespace rwtacho::analysis {

void unwrapCounts(Engine::Impl& m, const Observations& obs, const Geometry& g, const std::vector<double>& u,
                  bool haveTrajectory) {
  m.countsEff = obs.counts;
  const effects::CounterModel* counter = m.slots.counter;
  if (counter == nullptr) {
    return;
  }
  std::int64_t prev = -1;
  for (std::size_t n = 0; n < m.nSamples; ++n) {
    // what the model expects the sample's count to be: the trajectory's pulses, the reference's,
    // or the previous count
    const std::size_t e = m.sampleEnd[n];
    double expect = 0.0;
    if (haveTrajectory) {
      expect = static_cast<double>(g.index(u[e]) - g.index(u[e - 1]));
    } else if (m.hasRef) {
      expect = std::fabs(obs.refRpm[n]) * m.P / 60.0 * m.ts;
    } else {
      expect = prev < 0 ? static_cast<double>(obs.counts[n]) : static_cast<double>(prev);
    }
    m.countsEff[n] = counter->unwrap(obs.counts[n], expect);
    prev = m.countsEff[n];
  }
}

}  // namespace rwtacho::analysis
