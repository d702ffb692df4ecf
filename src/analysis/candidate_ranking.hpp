// The candidates of one diagnosis step, tried beside the current model and ranked best first
// (diagnose.cpp): on the whole log, or for a long log on its screen block, the most promising then
// refitted on the whole log.
#pragma once

#include <vector>

#include "candidate_fits.hpp"
#include "diagnosis_run.hpp"

namespace rwtacho::analysis {

// Prescreen of long logs: above this many samples every candidate is first tried on a central
// block of kPrescreenSamples; the kPrescreenKeep best by log-likelihood gain (and any within
// kPrescreenGainFraction of the best gain) go on to the screen block.
inline constexpr std::size_t kPrescreenAboveSamples = 12'000;
inline constexpr std::size_t kPrescreenSamples = 1'000;
inline constexpr std::size_t kPrescreenKeep = 3;
inline constexpr double kPrescreenGainFraction = 0.25;
/// Candidates within this much delta BIC of each other are tied (no evidence either way): the
/// library's order ranks them, so a tie always reads the same.
inline constexpr double kTiedDeltaBic = 1.0;

/// Every library effect not yet in the model (named `model`) that has an analysis model.
std::vector<const effects::Effect*> candidatesFor(const std::vector<std::string>& model);

/// Sorts by delta BIC, best first; candidates tied (kTiedDeltaBic) in the library's order.
void rankWithTies(std::vector<Tried>& tried);

/// Step stepNo's candidates tried beside model m and ranked best first (a screened candidate's
/// figures on the whole log's scale, the refitted ones first). What the ranking leaves to say
/// (a gain on the block that is no evidence) goes to step.note.
std::vector<Tried> rankCandidates(DiagnosisRun& run, const FittedModel& m, int stepNo, Step& step);

}  // namespace rwtacho::analysis
