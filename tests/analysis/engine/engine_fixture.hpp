// A hand-built Engine::Impl for the tests of the engine's parts: the boundary layout of a log
// without gaps (a reset boundary at t_1 - Ts, then one per sample), as the Engine's constructor
// lays it out, so each part can be called on its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine_impl.hpp"

namespace rwtacho::analysis::test {

/// One segment of n samples at t = Ts, 2 Ts, ..., with these counts (or zeros).
inline Engine::Impl makeImpl(int pulsesPerRev, double ts, std::size_t n, const std::vector<std::int64_t>& counts = {}) {
  Engine::Impl m;
  m.P = pulsesPerRev;
  m.ts = ts;
  m.nSamples = n;
  m.nBoundaries = n + 1;
  m.tB.resize(n + 1);
  m.isReset.assign(n + 1, 0);
  m.isReset[0] = 1;
  m.sampleEnd.resize(n);
  for (std::size_t b = 0; b <= n; ++b) {
    m.tB[b] = ts * static_cast<double>(b);
  }
  for (std::size_t i = 0; i < n; ++i) {
    m.sampleEnd[i] = i + 1;
  }
  m.countsEff = counts.empty() ? std::vector<std::int64_t>(n, 0) : counts;
  m.refBase.assign(n + 1, 0.0);
  m.nominalSpeed.assign(n + 1, 0.0);
  m.tCentre = 0.5 * (m.tB.front() + m.tB.back());
  m.tScale = 0.5 * (m.tB.back() - m.tB.front());
  return m;
}

}  // namespace rwtacho::analysis::test
