// The figures the diagnosis compares models by (diagnose.cpp and its parts): BIC, the error above
// the noise floor, and when a model fails a log.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "rwtacho/analysis/engine.hpp"

namespace rwtacho::analysis {

/// A model fails a log when its error exceeds its noise floor by more than this (nats per sample)
/// or more than this fraction of the counts falls outside the predicted set.
inline constexpr double kFailureExcessNats = 0.01;
inline constexpr double kFailureOutsideFraction = 0.001;
/// A count is outside the predicted set when the model gives it a probability below 1 / this
/// (Evaluation::outsideFraction): its nll exceeds ln(kOutsideOdds).
inline constexpr double kOutsideOdds = 1000.0;

/// BIC of a model of `dof` free parameters whose evaluation on n samples is ev.
inline double bic(const Evaluation& ev, int dof, std::size_t n) {
  return 2.0 * ev.meanNll * static_cast<double>(n) + dof * std::log(static_cast<double>(std::max<std::size_t>(n, 2)));
}

/// Excess of the error over the model's own noise floor, nats per sample.
inline double excess(const Evaluation& ev) { return std::max(0.0, ev.meanNll - std::max(ev.noiseFloor, 0.0)); }

/// True when the model of evaluation ev fails its log (the thresholds above).
inline bool modelFails(const Evaluation& ev) {
  return excess(ev) > kFailureExcessNats || ev.outsideFraction > kFailureOutsideFraction;
}

}  // namespace rwtacho::analysis
