// A candidate's own gain (diagnose.cpp's step): against the current model refitted alone, the
// same refinement every candidate's fit gives the accepted terms, not against its earlier fit.
#pragma once

#include <memory>

#include "candidate_fits.hpp"
#include "rwtacho/analysis/engine.hpp"

namespace rwtacho::analysis {

/// A candidate's fit gives the accepted terms more than one round of refits (Engine::fitAll: two
/// rounds when two terms are free), so the baseline it is measured against gets as many: the
/// model alone is refitted until a round no longer gains (at most kBaselineRounds rounds).
inline constexpr int kBaselineRounds = 3;
/// A round gains when the log-likelihood rises by more than this fraction of its size.
inline constexpr double kBaselineRoundGain = 1e-9;

/// Refits e's model in rounds (kBaselineRounds) until a round no longer gains.
void refitBaseline(Engine& e);

/// The current model refitted alone, the better of two: refined about its fitted state, and
/// fitted afresh with its terms searched in full (a candidate's fit gives a model of one free term
/// a second round of that term's full search, and a candidate whose fit started the model afresh
/// kept the better of the two). Evaluated with the noise floor.
struct Baseline {
  std::unique_ptr<Engine> engine;
  Evaluation eval;
};
Baseline fitBaseline(const Engine& current);

/// True (and t's evidence says so, with both figures) when t's own gain, its delta BIC against
/// the refitted model, is not above acceptDeltaBic: the gain came from refitting the model, which
/// every candidate shares (an effect fitted to nothing: a clock drift of 0 +- 0.2 ppm gaining as
/// much as an edge jitter and a counter width do). Sets t.c.ownDeltaBic either way.
bool ownGainTooSmall(const Engine& current, const Evaluation& currentEval, const Engine& refitted,
                     const Evaluation& refittedEval, Tried& t, double acceptDeltaBic);

}  // namespace rwtacho::analysis
