// Which screened candidates of a long log are refitted on the whole log, and which of those
// refits may run at the same time (diagnose.cpp's step loop).
#pragma once

#include <cstddef>
#include <vector>

namespace rwtacho::analysis {

/// The refits of one step. The best screened candidate (the first eligible one) is refitted when
/// it gains; the runner-up too unless it trails the best by more than `margin` (delta BIC on the
/// whole log's scale), measured from the lower of the best's screened and refitted figures (see
/// diagnose.cpp). When the runner-up is within `margin` of the best's screened figure, that lower
/// figure cannot exceed it either: the runner-up's refit does not depend on the best's, and both
/// run together (`together`). Otherwise it waits for the best's refitted figure (`runnerUpAfter`).
struct WholeLogRefits {
  std::vector<std::size_t> together;  ///< indices into the eligible list, refitted at the same time
  bool runnerUpAfter = false;         ///< eligible[1] is refitted after eligible[0] if runnerUpInReach()
};

/// `eligible`: the delta BIC of each candidate whose block gain is evidence (refit_evidence.hpp),
/// on the whole log's scale, best first.
WholeLogRefits planWholeLogRefits(const std::vector<double>& eligible, double margin);

/// After the best's refit: whether the runner-up (screened delta BIC `runnerUp`) is still within
/// `margin` of the lower of the best's screened and refitted figures.
bool runnerUpInReach(double bestScreened, double bestRefitted, double runnerUp, double margin);

}  // namespace rwtacho::analysis
