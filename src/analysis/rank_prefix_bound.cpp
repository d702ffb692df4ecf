// The bound from a line's first samples for progressiveStart()'s ranking (rank_prefix_bound.hpp).
#include "rank_prefix_bound.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "forward_thresholds.hpp"

namespace rwtacho::analysis {

namespace {
// the prefix bound's margin over the rounding of the sums (relative, as the forward pass's own)
constexpr double kRankPrefixMargin = 1e-9;
// layLine()'s calls that rebuilt the slots and prepared the slip tables (lineTablePreparations())
std::atomic<std::size_t> gLineTablePreparations{0};
}  // namespace

Emission layLine(Engine::Impl& m, const std::vector<std::unique_ptr<effects::ModelTerm>>& terms,
                 const Observations& obs, const std::vector<double>& offsets, double u0, double nuPerSec,
                 std::vector<double>& u, std::vector<double>& speed, bool keepTables) {
  const bool keep = keepTables && !m.pulseSlips.active();
  if (!keep) {
    rebuildSlots(terms, m.slots, m.hasRef, m.P);
  }
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    u[b] = u0 + nuPerSec * (m.tB[b] - m.tB[0]);
  }
  const Geometry g{&offsets, m.P};
  deriveFromTrajectory(m, obs, g, u, speed);
  if (!keep) {
    prepareSlips(m);
    gLineTablePreparations.fetch_add(1, std::memory_order_relaxed);
  }
  return Emission{&m, g, &u, &speed, kStructureEmissionFloor};
}

std::size_t lineTablePreparations() { return gLineTablePreparations.load(); }

std::vector<double> restAfterSamples(Engine::Impl& m, double slipFloor) {
  const int tw = 2 * m.deltaHalf + 1;
  const bool uniform = m.slots.slips.empty();
  const double* t0 = uniform ? slipPmf(m, 0, slipFloor) : nullptr;
  std::vector<double> scratch(static_cast<std::size_t>(tw), 0.0);
  std::vector<double> rest(m.nSamples + 1, 0.0);
  for (std::size_t s = m.nSamples; s-- > 0;) {
    const double* trans = transitions(m, m.countsEff[s], uniform, t0, slipFloor, scratch);
    double sum = 0.0;
    for (int d = 0; d < tw; ++d) {
      sum += trans[d];
    }
    rest[s] = rest[s + 1] + std::max(std::log(sum), std::log(kMinSum));
  }
  return rest;
}

double rankLinePrefixBound(Engine::Impl& m, const std::vector<std::unique_ptr<effects::ModelTerm>>& terms,
                           const Observations& obs, const std::vector<double>& offsets, double u0, double nuPerSec,
                           std::vector<double>& u, std::vector<double>& speed, double slipFloor, std::size_t prefixB,
                           const std::vector<double>& restAfter, bool keepTables) {
  const std::size_t all = m.nBoundaries;
  m.nBoundaries = prefixB;
  const Emission em = layLine(m, terms, obs, offsets, u0, nuPerSec, u, speed, keepTables);
  std::size_t samples = 0;
  std::size_t counted = 0;  // the samples at boundaries before the prefix's last
  for (std::size_t b = 0; b < prefixB; ++b) {
    if (m.isReset[b] == 0) {
      ++samples;
      counted += b + 1 < prefixB ? 1U : 0U;
    }
  }
  std::vector<double> nll(samples, 0.0);
  ForwardOut fo;
  fo.nll = &nll;
  runForward(m, em, slipFloor, fo);
  m.nBoundaries = all;
  double ll = 0.0;
  for (std::size_t s = 0; s < counted; ++s) {
    ll += -nll[s];
  }
  return ll + restAfter[counted];
}

bool rankPrefixUsable(const Engine::Impl& m) {
  return m.slots.edgeFilter == nullptr && m.slots.counter == nullptr && !m.pulseSlips.active();
}

std::size_t rankPrefixBoundaries(const Engine::Impl& m, std::size_t want) {
  std::size_t samples = 0;
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    if (samples == want) {
      return 3 * (b + 1) <= 2 * m.nBoundaries ? b + 1 : 0;
    }
    samples += m.isReset[b] == 0 ? 1U : 0U;
  }
  return 0;
}

bool rankPrefixRulesOut(double most, double bound) {
  return most + kRankPrefixMargin * (1.0 + std::fabs(bound)) < bound;
}

}  // namespace rwtacho::analysis
