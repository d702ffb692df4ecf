// Whether a candidate's fit also starts from scratch (diagnose.cpp's planCandidate): when the
// current model's fitted state is a poor start for it.
#pragma once

#include "rwtacho/analysis/engine.hpp"

namespace rwtacho::analysis {

/// True when the fitted model whose evaluation is `ev` is a poor start for a candidate: its most
/// likely path holds many slips that its own slip channels do not explain (a broken path: missed
/// pulses, a counter wrap, a debounce not yet in the model), or it predicts almost nothing.
/// Slips the model's channels expect (ev.expectedSlip: a missed_pulses already accepted) are not
/// counted, up to three standard deviations of their number.
bool needsFreshStart(const Evaluation& ev);

}  // namespace rwtacho::analysis
