// What the parts of one diagnosis share (diagnose.cpp, candidate_ranking.cpp, acceptance.cpp):
// the log and options, the timer, the model reached so far, and the names they speak of it by.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "candidate_fits.hpp"
#include "phase_timer.hpp"
#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/engine.hpp"

namespace rwtacho::analysis {

/// One run of the diagnosis on one log.
struct DiagnosisRun {
  DiagnosisRun(const Observations& o, const AnalyzeOptions& op, PhaseTimer& t)
      : obs(o), opt(op), timer(t), n(o.size()), screen(n > op.screenAboveSamples && n > op.screenSamples) {}
  const Observations& obs;
  const AnalyzeOptions& opt;
  PhaseTimer& timer;
  std::map<std::string, HalfCost> costs;  ///< what each candidate's fits took so far (scheduling only)
  std::size_t n;                          ///< the log's samples
  /// a long log screens the candidates on a block (screen_block.hpp), then refits the best on all of it
  bool screen;
};

/// The model the diagnosis has reached: fitted to the whole log, evaluated with its noise floor.
struct FittedModel {
  std::unique_ptr<Engine> engine;
  Evaluation ev;
};

/// "paper + a + b" for a model of terms v.
std::string modelName(const std::vector<std::string>& v);
/// The names of e's terms, in order.
std::vector<std::string> termNames(const Engine& e);
/// An effect's place in the library's order (effects::allEffects()), or its size when unknown.
std::size_t registryIndex(const std::string& name);
/// Marks every term of the model as fitted to its log (ModelTerm::setWarm): the candidates' fits
/// on the same log then refine these terms about their values instead of searching afresh.
void markWarm(const Engine& e);
/// "step k" for step index stepNo (from 0).
std::string stepName(int stepNo);

}  // namespace rwtacho::analysis
