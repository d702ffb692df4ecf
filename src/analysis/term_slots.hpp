// What a model term contributes to the model, read from its ModelSlots (no name checks): the
// traits the diagnosis needs of a term (diagnose.cpp, claim_checks.cpp).
#pragma once

#include "rwtacho/effects/model_term.hpp"

namespace rwtacho::analysis {

/// True for a term that places the pulses (ModelSlots placement or fixedOffsets).
bool placesPulses(const effects::ModelTerm& t);

/// What kind of claim a term's evidence makes: a slip channel of scope Count claims its slips are
/// random (not tied to the wheel phase, at a rate constant in time); a jitter claims its noise is
/// random (not tied to the wheel phase). A channel that depends on which pulses pass (scope Pulse
/// or Sample) makes no such claim: its slips are meant to follow a pulse or the log's history.
struct ClaimKind {
  bool slips = false;
  bool jitter = false;
};
ClaimKind claimKind(const effects::ModelTerm& t);

}  // namespace rwtacho::analysis
