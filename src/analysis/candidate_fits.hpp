// A candidate effect's fit beside the current model (diagnose.cpp's step): planned, run in
// independent halves on the fit threads, and finished into its figures.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/effect.hpp"

namespace rwtacho::analysis {

/// A candidate tried: its figures, and its fitted model with that model's evaluation (no engine
/// when it was not fitted: not identifiable in the log).
struct Tried {
  Candidate c;
  std::unique_ptr<Engine> engine;
  Evaluation eval;
  bool freshWon = false;  ///< the fit from scratch was strictly better than the warm one
};

/// One candidate's fit in up to two independent halves that may run on different threads: warm
/// (the candidate added to a copy of the current model) and, when the current model is a poor
/// start, fresh (the model with the candidate fitted from scratch). finishCandidate() keeps the
/// better, so the result does not depend on which half ran first or where.
struct CandidateFit {
  const Engine* current = nullptr;
  const Evaluation* currentEval = nullptr;
  const effects::Effect* effect = nullptr;
  bool withNoiseFloor = false;
  bool identifiable = true;
  bool needFresh = false;
  std::unique_ptr<Engine> warm, fresh;
  Evaluation warmEval, freshEval;
};

/// The fit of effect e beside `current` (evaluated as currentEval, both outliving the fit);
/// withNoiseFloor: its evaluation computes the noise floor too.
CandidateFit planCandidate(const Engine& current, const Evaluation& currentEval, const effects::Effect* e,
                           bool withNoiseFloor);
/// The warm half: the candidate added to a copy of the current model's fitted state.
void fitWarm(CandidateFit& f);
/// The fresh half: the current model's terms and the candidate fitted from scratch.
void fitFresh(CandidateFit& f);
/// The better half (the warm one on a tie) into the candidate's figures against the current model.
Tried finishCandidate(CandidateFit& f);

/// What each half of a candidate's fit took on an earlier block, seconds per sample.
struct HalfCost {
  double warm = -1.0;  ///< seconds per sample, < 0 when not measured yet
  double fresh = -1.0;
};

/// The halves of several candidates' fits on `threads` threads, the most expensive first (by
/// `costs`, per candidate name; unknown first, in list order). Each half's time goes into
/// `costs`; onDone(fit, seconds) is called once per fit, when its last half is done (at once,
/// with 0 s, for one that is not identifiable). Scheduling only: every half is independent and
/// deterministic, so the order and the threads do not change any result.
void runCandidateFits(std::vector<CandidateFit>& fits, unsigned threads, std::map<std::string, HalfCost>& costs,
                      const std::function<void(std::size_t, double)>& onDone);

/// Threads for the candidate fits: the option, or every core.
unsigned candidateThreads(const AnalyzeOptions& opt);

}  // namespace rwtacho::analysis
