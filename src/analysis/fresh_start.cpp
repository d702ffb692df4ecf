// Whether a candidate's fit also starts from scratch (fresh_start.hpp).
#include "fresh_start.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace rwtacho::analysis {

namespace {
constexpr double kManySlipsPerSample = 0.005;  // unexplained slips above this per sample: a broken path
constexpr double kBrokenOutside = 0.2;         // most counts are not even nearly predicted
constexpr double kExpectedSpread = 3.0;        // standard deviations of the expected slips' number
}  // namespace

bool needsFreshStart(const Evaluation& ev) {
  double slips = 0.0;
  for (const std::int64_t s : ev.slip) {
    slips += static_cast<double>(std::llabs(s));
  }
  double expected = 0.0;
  for (const double x : ev.expectedSlip) {
    expected += x;
  }
  // the number of slips a channel produces is about Poisson: its spread is the root of the mean
  const double unexplained = expected > 0.0 ? slips - expected - kExpectedSpread * std::sqrt(expected) : slips;
  const bool manySlips = unexplained > kManySlipsPerSample * static_cast<double>(ev.slip.size());
  return manySlips || ev.outsideFraction > kBrokenOutside;
}

}  // namespace rwtacho::analysis
