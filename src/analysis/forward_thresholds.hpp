// The forward pass's and Viterbi's thresholds, shared by the dense steps (forward_pass.cpp) and
// the steps of slip channels by pulse or history (pulse_forward.cpp).
#pragma once

namespace rwtacho::analysis {

// States below this (relative to the window's total or maximum) carry no weight worth the work:
// below the floors' products (1e-6 squared), far below any reported digit.
constexpr double kPrune = 1e-13;         // forward pass (probabilities, normalised to sum 1)
constexpr double kPruneViterbi = 1e-24;  // Viterbi (relative to the best state): paths this far
                                         // behind do not come back within a window of states
constexpr double kEntropyPrune = 1e-12;  // the noise floor's predictive sum skips states below this
constexpr double kMinSum = 1e-300;       // a sample nothing explains: its probability, not zero

}  // namespace rwtacho::analysis
