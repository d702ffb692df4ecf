// Which of a step's ranked candidates is accepted, and what the step says of the others
// (diagnose.cpp): no catch-all acceptance, a gain must be the candidate's own and its claims hold.
#pragma once

#include <cstddef>
#include <vector>

#include "candidate_fits.hpp"
#include "diagnosis_run.hpp"
#include "own_gain.hpp"

namespace rwtacho::analysis {

/// A step's choice among its ranked candidates.
struct Acceptance {
  std::size_t chosen = 0;  ///< the candidate named first (the best when none is accepted)
  bool accept = false;     ///< it is added to the model
  Baseline refitted;       ///< the model refitted alone (no engine when it was not needed)
};

/// The best candidate above the threshold whose own gain (own_gain.hpp) and claims
/// (claim_checks.hpp) hold; accepted when it was fitted on the whole log and the model fails it
/// (`failure`) or an earlier step added an effect. The baseline is fitted once, when the first
/// candidate that could be accepted is met, and only for a model with terms.
Acceptance chooseCandidate(DiagnosisRun& run, const FittedModel& m, std::vector<Tried>& tried, bool failure,
                           int stepNo);

/// The step's notes on candidates whose gain is the refit's or whose claim failed.
void noteRejected(const std::vector<Tried>& tried, Step& step);

/// The step's notes on a best candidate the log barely prefers: a runner-up within the threshold
/// of it (this note replaces the others), or one that predicts the counts far better for more
/// parameters. `chosen` is the candidate named first.
void noteTies(const AnalyzeOptions& opt, const std::vector<Tried>& tried, std::size_t chosen, Step& step);

/// When nothing is accepted and the model refitted alone is better than its earlier fit: that
/// refit becomes the model (it adds no effect and no parameter) and the step's note says so.
void keepBetterRefit(DiagnosisRun& run, FittedModel& m, Acceptance& a, Step& step);

/// Candidates the log cannot tell apart from the accepted one (within the threshold of it, their
/// own gains and claims checked the same way): named in step.aliases, with their figures.
void nameAliases(const DiagnosisRun& run, const FittedModel& m, std::vector<Tried>& tried, const Acceptance& a,
                 Step& step);

}  // namespace rwtacho::analysis
