#include "candidate_ranking.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <utility>

#include "refit_evidence.hpp"
#include "rwtacho/effects/registry.hpp"
#include "screen_block.hpp"
#include "whole_log_refits.hpp"

namespace rwtacho::analysis {

std::vector<const effects::Effect*> candidatesFor(const std::vector<std::string>& model) {
  std::vector<const effects::Effect*> todo;
  for (const effects::Effect* e : effects::allEffects()) {
    bool present = false;
    for (const auto& name : model) {
      present = present || name == e->name();
    }
    if (!present && e->makeTerm()) {
      todo.push_back(e);
    }
  }
  return todo;
}

namespace {

void byDeltaBic(std::vector<Tried>::iterator from, std::vector<Tried>::iterator to) {
  std::stable_sort(from, to, [](const Tried& a, const Tried& b) { return a.c.deltaBic > b.c.deltaBic; });
}

/// The screen block of step stepNo: the current model's terms fitted to it, evaluated there.
FittedModel fitScreenBlock(DiagnosisRun& run, const FittedModel& m, int stepNo) {
  FittedModel b;
  const std::size_t first = screenBlockStart(m.ev, 0, run.n, run.opt.screenSamples);
  b.engine = std::make_unique<Engine>(run.obs.slice(first, run.opt.screenSamples));
  b.engine->setTerms(m.engine->cloneTerms());
  run.timer.report(stepName(stepNo) + ": fit the screen block");
  b.engine->fitAll();
  markWarm(*b.engine);
  b.ev = b.engine->evaluate(false);
  run.timer.mark("screen block: fit");
  return b;
}

/// The candidates of `list` tried beside `on`: independent (each fits its own copy of the
/// model), so on all the fit threads; the results do not depend on the order or the threads.
std::vector<Tried> tryCandidates(DiagnosisRun& run, const Engine& on, const Evaluation& onEval,
                                 const std::vector<const effects::Effect*>& list, const std::string& phase) {
  std::atomic<std::size_t> finished{0};
  const double phaseStart = run.timer.elapsed();
  run.timer.report(phase, "", 0, list.size(), phaseStart);
  std::vector<CandidateFit> fits;
  for (const effects::Effect* e : list) {
    fits.push_back(planCandidate(on, onEval, e, false));
  }
  runCandidateFits(fits, candidateThreads(run.opt), run.costs, [&](std::size_t i, double sec) {
    if (run.opt.timing) {
      std::fprintf(stderr, "timing:   candidate %-18s %8.3f s\n", list[i]->name().c_str(), sec);
    }
    run.timer.report(phase, list[i]->name(), finished.fetch_add(1) + 1, list.size(), phaseStart);
  });
  std::vector<Tried> tried(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    tried[i] = finishCandidate(fits[i]);
  }
  run.timer.mark("candidates");
  return tried;
}

/// A long log first tries every candidate on a small central block (prescreen): only the most
/// promising stay in `todo` for the screen block, the others are returned with the small block's
/// figures (scaled like the screen's). Ranked by log-likelihood gain per sample, not BIC, so a
/// many-parameter effect (nonuniformity) is not dropped for its penalty on a short block.
std::vector<Tried> prescreen(DiagnosisRun& run, const FittedModel& m, std::vector<const effects::Effect*>& todo,
                             const std::string& step) {
  const std::size_t nPre = std::min(kPrescreenSamples, run.opt.screenSamples);
  const std::size_t screenFirst = screenBlockStart(m.ev, 0, run.n, run.opt.screenSamples);
  Engine pre(run.obs.slice(screenBlockStart(m.ev, screenFirst, run.opt.screenSamples, nPre), nPre));
  pre.setTerms(m.engine->cloneTerms());
  pre.fitAll();
  markWarm(pre);
  const Evaluation preEval = pre.evaluate(false);
  std::vector<Tried> preTried = tryCandidates(run, pre, preEval, todo, step + ": candidates (prescreen block)");
  std::vector<double> gain(todo.size());
  double bestGain = 0.0;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const Candidate& c = preTried[i].c;
    gain[i] = c.identifiable ? preEval.meanNll - c.error : -INFINITY;
    bestGain = std::max(bestGain, gain[i]);
  }
  std::vector<std::size_t> order(todo.size());
  std::iota(order.begin(), order.end(), 0U);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gain[a] > gain[b]; });
  std::vector<const effects::Effect*> kept;
  std::vector<Tried> pruned;
  for (std::size_t r = 0; r < order.size(); ++r) {
    const std::size_t i = order[r];
    if (r < kPrescreenKeep || (bestGain > 0.0 && gain[i] >= kPrescreenGainFraction * bestGain)) {
      kept.push_back(todo[i]);
    } else {
      Tried t = std::move(preTried[i]);
      t.c.deltaBic = scaleScreenedDeltaBic(t.c.deltaBic, t.c.extraDof, nPre, run.n);
      t.c.screened = true;
      pruned.push_back(std::move(t));
    }
  }
  // the kept ones in the library's order, as without the prescreen
  std::stable_sort(kept.begin(), kept.end(), [](const effects::Effect* a, const effects::Effect* b) {
    return registryIndex(a->name()) < registryIndex(b->name());
  });
  todo = std::move(kept);
  return pruned;
}

/// The screen's delta BIC scales with the log's length (the same evidence per sample): every
/// screened candidate on the whole log's scale. A gain on the block that fitting the candidate's
/// parameters to noise gives (the likelihood-ratio test) is no evidence, however large it looks
/// scaled by N / block: such a candidate is not refitted on the whole log (refit_evidence.hpp).
void scaleScreened(const DiagnosisRun& run, std::vector<Tried>& tried, Step& step) {
  const std::size_t block = run.opt.screenSamples;
  for (Tried& t : tried) {
    const double pBlock = blockGainPValue(t.c.deltaBic, t.c.extraDof, block);
    t.c.deltaBic = scaleScreenedDeltaBic(t.c.deltaBic, t.c.extraDof, block, run.n);
    t.c.screened = true;
    t.c.blockNoise = t.c.identifiable && t.engine && !(pBlock < kRefitEvidenceP);
    if (t.c.blockNoise && t.c.deltaBic > 0.0) {
      std::ostringstream o;
      o.precision(3);
      o << (step.note.empty() ? "" : "; ") << t.c.effect << "'s delta BIC of " << t.c.deltaBic << " is its gain on the "
        << block << "-sample screen block scaled to the whole log, "
        << "but on the block that gain is what fitting " << t.c.extraDof
        << " parameter(s) to noise gives (likelihood-ratio test p = " << pBlock << ", evidence needs p < "
        << kRefitEvidenceP << "): it was not refitted on the whole log";
      step.note += o.str();
    }
  }
}

/// The screened candidates `eligible[batch[k]]` of `tried` refitted on the whole log beside m,
/// together: each fits its own copy of the whole log's model, and each half of each is
/// deterministic, so on the threads together their results are the same as one after the other.
void refitBatch(DiagnosisRun& run, const FittedModel& m, int stepNo, std::vector<Tried>& tried,
                const std::vector<std::size_t>& eligible, const std::vector<std::size_t>& batch) {
  std::string what;
  std::vector<CandidateFit> fits;
  for (std::size_t k = 0; k < batch.size(); ++k) {
    const Tried& t = tried[eligible[batch[k]]];
    what += (k == 0 ? "" : " and ") + t.c.effect;
    // its warm and fresh halves are independent too. The fresh half (a cold structure fit of the
    // whole log, the refit's largest cost on a long log) only when it was strictly better on the
    // block: the block is a part of the same log
    fits.push_back(planCandidate(*m.engine, m.ev, effects::findEffect(t.c.effect), true));
    fits.back().needFresh = fits.back().needFresh && t.freshWon;
  }
  run.timer.report(stepName(stepNo) + ": refit " + what + " on the whole log");
  runCandidateFits(fits, candidateThreads(run.opt), run.costs, [&](std::size_t k, double sec) {
    if (run.opt.timing) {
      std::fprintf(stderr, "timing:   refit %-22s %8.3f s\n", fits[k].effect->name().c_str(), sec);
    }
  });
  for (std::size_t k = 0; k < batch.size(); ++k) {
    tried[eligible[batch[k]]] = finishCandidate(fits[k]);
  }
  run.timer.mark("refit on the whole log");
}

/// The most promising screened candidates refitted on the whole log (the runner-up too when the
/// screen cannot separate them: whole_log_refits.hpp); the refitted ones first (the whole log's
/// figures, best first), then the screened ones as they were. `tried` is ranked on the whole log's
/// scale.
void refitOnWholeLog(DiagnosisRun& run, const FittedModel& m, int stepNo, std::vector<Tried>& tried) {
  std::vector<std::size_t> eligible;  // candidates whose gain on the block is evidence, best first
  for (std::size_t i = 0; i < tried.size(); ++i) {
    if (!tried[i].c.blockNoise) {
      eligible.push_back(i);
    }
  }
  // the runner-up is compared with the best's screened figure, not its refitted one: a refitted
  // figure is the whole log's, the runner-up's the block's scaled up, and where the failure is
  // heavier on the block than elsewhere the two differ by far more than the candidates do (two
  // jitters that fit the block equally, 2 000 apart on the whole log's scale); and with the
  // refitted figure when that is lower (a best whose whole-log fit gains less than its block
  // promised leaves room for the runner-up)
  const double bestScreened = eligible.empty() ? 0.0 : tried[eligible.front()].c.deltaBic;
  std::vector<double> eligibleBic;
  for (std::size_t r = 0; r < eligible.size() && r < 2; ++r) {
    eligibleBic.push_back(tried[eligible[r]].c.deltaBic);
  }
  const double scaleUp = static_cast<double>(run.n) / static_cast<double>(run.opt.screenSamples);
  const double margin = 2.0 * run.opt.acceptDeltaBic * scaleUp;
  const WholeLogRefits plan = planWholeLogRefits(eligibleBic, margin);
  std::size_t refit = 0;
  if (!plan.together.empty()) {
    refitBatch(run, m, stepNo, tried, eligible, plan.together);
    refit += plan.together.size();
  }
  if (plan.runnerUpAfter &&
      runnerUpInReach(bestScreened, tried[eligible[0]].c.deltaBic, tried[eligible[1]].c.deltaBic, margin)) {
    refitBatch(run, m, stepNo, tried, eligible, {1});
    refit += 1;
  }
  std::stable_partition(tried.begin(), tried.end(), [](const Tried& t) { return !t.c.screened; });
  byDeltaBic(tried.begin(), tried.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(refit, tried.size())));
}

}  // namespace

void rankWithTies(std::vector<Tried>& tried) {
  byDeltaBic(tried.begin(), tried.end());
  for (std::size_t i = 1; i < tried.size(); ++i) {
    for (std::size_t j = i; j > 0 && tried[j - 1].c.deltaBic - tried[j].c.deltaBic < kTiedDeltaBic &&
                            registryIndex(tried[j].c.effect) < registryIndex(tried[j - 1].c.effect);
         --j) {
      std::swap(tried[j - 1], tried[j]);
    }
  }
}

std::vector<Tried> rankCandidates(DiagnosisRun& run, const FittedModel& m, int stepNo, Step& step) {
  FittedModel block;
  if (run.screen) {
    block = fitScreenBlock(run, m, stepNo);
  }
  const FittedModel& base = run.screen ? block : m;
  std::vector<const effects::Effect*> todo = candidatesFor(step.model);
  std::vector<Tried> pruned;
  if (run.screen && run.n > kPrescreenAboveSamples && todo.size() > kPrescreenKeep) {
    pruned = prescreen(run, m, todo, stepName(stepNo));
  }
  std::vector<Tried> tried = tryCandidates(run, *base.engine, base.ev, todo,
                                           stepName(stepNo) + ": candidates" + (run.screen ? " (screen block)" : ""));
  rankWithTies(tried);
  if (run.screen) {
    scaleScreened(run, tried, step);
    for (Tried& t : pruned) {
      tried.push_back(std::move(t));  // already on the whole log's scale
    }
    byDeltaBic(tried.begin(), tried.end());
    refitOnWholeLog(run, m, stepNo, tried);
  }
  return tried;
}

}  // namespace rwtacho::analysis
