#include "rwtacho/analysis/diagnose.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include "candidate_fits.hpp"
#include "claim_checks.hpp"
#include "diagnosis_figures.hpp"
#include "own_gain.hpp"
#include "refit_evidence.hpp"
#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/model_term.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/model/equations.hpp"
#include "screen_block.hpp"
#include "term_slots.hpp"
#include "whole_log_refits.hpp"

namespace rwtacho::analysis {

namespace {

// Prescreen of long logs (analyzeOnce): above this many samples every candidate is first tried on
// a central block of kPrescreenSamples; the kPrescreenKeep best by log-likelihood gain (and any
// within kPrescreenGainFraction of the best gain) go on to the screen block.
constexpr std::size_t kPrescreenAboveSamples = 12'000;
constexpr std::size_t kPrescreenSamples = 1'000;
constexpr std::size_t kPrescreenKeep = 3;
constexpr double kPrescreenGainFraction = 0.25;

std::string names(const std::vector<std::string>& v) {
  if (v.empty()) {
    return "paper";
  }
  std::string s = "paper";
  for (const auto& x : v) {
    s += " + " + x;
  }
  return s;
}

std::vector<std::string> termNames(const Engine& e) {
  std::vector<std::string> v;
  for (const auto& t : e.terms()) {
    v.push_back(t->effect().name());
  }
  return v;
}

std::size_t registryIndex(const std::string& name) {
  const auto& all = effects::allEffects();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i]->name() == name) {
      return i;
    }
  }
  return all.size();
}

/// A jitter whose angle sigma exceeds this fraction of a pulse spacing gets a caution in the verdict
/// (a tacho pickup or an OBC timer is usually far better; the tutorial's stand-in is 0.3). A caution
/// only: a true jitter can be this large (2 ms of edge jitter at 613 rpm, P 24, is 0.49), and the
/// sigma alone cannot tell a true one from a stand-in.
constexpr double kImplausibleJitterSpacings = 0.2;

}  // namespace

namespace {

SpeedCheck speedCheck(const Observations& obs, const Evaluation& ev, double thetaEDeg) {
  SpeedCheck sc;
  sc.againstReference = obs.hasRef();
  sc.oneCountRpm = model::oneCountRpm(obs.pulsesPerRev, obs.tsSec);
  sc.thetaEDeg = thetaEDeg;
  sc.misplacementRpm = model::misplacementSpeedErrorRpm(thetaEDeg, obs.tsSec);
  const std::size_t n = obs.size();
  double s = 0.0;
  double s2 = 0.0;
  std::size_t in12 = 0;
  std::size_t in21 = 0;
  std::size_t in30 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double wM = model::measuredRpm(static_cast<double>(obs.counts[i]), obs.pulsesPerRev, obs.tsSec);
    // the reference for a sample is its mean speed: the mean of the instantaneous values at its two ends
    double w = std::fabs(ev.speedRpm[i]);
    if (obs.hasRef()) {
      const double prev = i > 0 ? std::fabs(obs.refRpm[i - 1]) : std::fabs(obs.refRpm[i]);
      w = 0.5 * (prev + std::fabs(obs.refRpm[i]));
    }
    const double e = wM - w;
    s += e;
    s2 += e * e;
    sc.maxAbsErrorRpm = std::max(sc.maxAbsErrorRpm, std::fabs(e));
    const double tol = 1e-9 * sc.oneCountRpm;
    in12 += model::speedBoundsIdeal(wM, obs.pulsesPerRev, obs.tsSec).contains(w) || std::fabs(e) <= sc.oneCountRpm + tol
                ? 1U
                : 0U;
    in21 += std::fabs(e) <= 3.0 * sc.oneCountRpm + tol ? 1U : 0U;
    in30 += std::fabs(e) <= sc.oneCountRpm + sc.misplacementRpm + tol ? 1U : 0U;
  }
  const double dn = static_cast<double>(std::max<std::size_t>(n, 1));
  sc.meanErrorRpm = s / dn;
  sc.rmsErrorRpm = std::sqrt(s2 / dn);
  sc.withinEq12 = static_cast<double>(in12) / dn;
  sc.withinEq21 = static_cast<double>(in21) / dn;
  sc.withinEq30 = static_cast<double>(in30) / dn;
  return sc;
}

std::vector<std::unique_ptr<effects::ModelTerm>> userTerms(const AnalyzeOptions& opt, std::string& err) {
  std::vector<std::unique_ptr<effects::ModelTerm>> terms;
  for (const auto& spec : opt.userEffects) {
    const effects::Effect* e = nullptr;
    err = effects::resolve(spec, e);
    if (!err.empty()) {
      return {};
    }
    auto t = e->makeTerm();
    if (!t) {
      err = "effect '" + spec.name + "' has no analysis model";
      return {};
    }
    for (const auto& other : terms) {
      if (other->effect().name() == spec.name) {
        err = "effect '" + spec.name + "' given twice";
        return {};
      }
    }
    err = t->setFixed(spec.params);
    if (!err.empty()) {
      return {};
    }
    terms.push_back(std::move(t));
  }
  return terms;
}

/// The largest pulse misplacement the model's terms imply (ModelTerm::misplacementDeg), deg.
double thetaEOf(const Engine& e) {
  double theta = 0.0;
  for (const auto& t : e.terms()) {
    theta = std::max(theta, t->misplacementDeg(e));
  }
  return theta;
}

/// Marks every term of the model as fitted to its log (ModelTerm::setWarm): the candidates' fits
/// on the same log then refine these terms about their values instead of searching afresh.
void markWarm(const Engine& e) {
  for (const auto& t : e.terms()) {
    t->setWarm(e.observations().size());
  }
}

}  // namespace

namespace {
std::string analyzeOnce(const Observations& obs, const AnalyzeOptions& opt, AnalysisResult& out);
}  // namespace

std::string analyze(const Observations& obs, const AnalyzeOptions& opt, AnalysisResult& out) {
  std::string err = analyzeOnce(obs, opt, out);
  out.refInLog = obs.hasRef();
  std::size_t accepted = 0;
  for (const Step& st : out.steps) {
    accepted += st.added.empty() ? 0U : 1U;
  }
  // A clean answer with the reference (one effect, explained) stands. Otherwise ask the counts
  // alone: a reference that does not describe the wheel shows up as needing several effects (or
  // none fitting) where the counts alone need one.
  if (!err.empty() || !obs.hasRef() || !opt.diagnose || !out.failure || (out.explained && accepted <= 1)) {
    return err;
  }
  Observations countsOnly = obs;
  countsOnly.refRpm.clear();
  AnalysisResult alt;
  RefRerun rr;
  rr.ran = true;
  {
    std::ostringstream o;
    o << "with ref_rpm the diagnosis "
      << (out.explained ? "needed " + std::to_string(accepted) + " effects"
                        : std::string(accepted == 0 ? "accepted no effect" : "left the failure unexplained"))
      << ", which a reference that does not describe the wheel would also cause; the whole diagnosis ran a second "
         "time from the counts alone to compare";
    rr.reason = o.str();
  }
  err = analyzeOnce(countsOnly, opt, alt);
  if (!err.empty()) {
    rr.otherRef = "without ref_rpm";
    rr.otherVerdict = "the second run failed: " + err;
    out.rerun = rr;
    return "";
  }
  const double n = static_cast<double>(std::max<std::size_t>(obs.size(), 2));
  const double bicRef = 2.0 * n * out.final.meanNll + out.finalDof * std::log(n);
  const double bicAlt = 2.0 * n * alt.final.meanNll + alt.finalDof * std::log(n);
  // Only when the counts alone need an effect too: if they fit the bare paper model while the
  // reference disagrees, the reference is what shows the effect (a clock error, a counter wrap)
  // and dropping it would hide it. And only for a run that explains the log: a reference is data,
  // and a run without it that leaves the failure unexplained as well has not shown it wrong (it
  // gains by BIC because the fitted speed absorbs part of the failure, e.g. the mean rate of a
  // chattering mark's extra pulses).
  // Nor for a run that explains the log only through a jitter of implausible size: that jitter may
  // stand in for what the reference shows (a chattering mark's extra pulses), so the data stays.
  if (alt.failure && alt.explained && alt.jitterCaution.empty() && bicAlt + opt.acceptDeltaBic < bicRef) {
    std::ostringstream o;
    o.precision(4);
    o << "ref_rpm was not used: with it the best model is " << names(out.finalModel) << " (error " << out.final.meanNll
      << ", " << out.finalDof << " parameters), from the counts alone it is " << names(alt.finalModel) << " (error "
      << alt.final.meanNll << ", " << alt.finalDof << " parameters), better by BIC " << (bicRef - bicAlt)
      << ". A reference sampled at the sample instants cannot follow a speed that varies within a "
         "sample (a fast ripple aliases into it), or it is not the true speed";
    alt.refNote = o.str();
    alt.refInLog = true;
    alt.verdict = alt.verdict + " (ref_rpm not used: see the note)";
    rr.adopted = true;
    rr.otherRef = "with ref_rpm";
    rr.otherModel = out.finalModel;
    rr.otherError = out.final.meanNll;
    rr.otherVerdict = out.verdict;
    alt.rerun = rr;
    out = std::move(alt);
  } else {
    std::ostringstream o;
    o.precision(4);
    rr.otherRef = "without ref_rpm";
    rr.otherModel = alt.finalModel;
    rr.otherError = alt.final.meanNll;
    rr.otherVerdict = alt.verdict;
    o << (!alt.failure     ? "the counts alone fit the bare paper model, so ref_rpm is what shows the effect; "
          : !alt.explained ? "the counts alone do not explain the log either, so the reference is kept; "
          : !alt.jitterCaution.empty()
              ? "the counts alone explain the log only with a jitter of implausible size, which may stand in for "
                "what the reference shows, so the reference is kept; "
              : "")
      << "BIC with ref_rpm " << bicRef << ", without " << bicAlt << ": the result with ref_rpm stands";
    rr.reason += "; " + o.str();
    out.rerun = rr;
  }
  return "";
}

namespace {

/// Phase timing (AnalyzeOptions::timing) and progress reports (AnalyzeOptions::progress).
struct PhaseTimer {
  explicit PhaseTimer(const AnalyzeOptions& o) : opt(o) {}
  const AnalyzeOptions& opt;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point t0 = start;
  std::mutex lock;
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
  void mark(const char* what) {
    if (opt.timing) {
      const auto t = std::chrono::steady_clock::now();
      std::fprintf(stderr, "timing: %-28s %8.3f s\n", what, std::chrono::duration<double>(t - t0).count());
      t0 = t;
    }
  }
  /// A phase begins (or a candidate of it ended): one progress report.
  void report(const std::string& phase, const std::string& candidate = "", std::size_t done = 0, std::size_t total = 0,
              double phaseStartSec = 0.0) {
    if (!opt.progress) {
      return;
    }
    Progress p;
    p.phase = phase;
    p.candidate = candidate;
    p.done = done;
    p.total = total;
    p.elapsedSec = elapsed();
    if (done > 0 && total >= done) {
      // the candidates so far took this long each; the rest run on the same threads
      p.phaseLeftSec = (p.elapsedSec - phaseStartSec) / static_cast<double>(done) * static_cast<double>(total - done);
    }
    const std::lock_guard<std::mutex> g(lock);
    opt.progress(p);
  }
};

std::string analyzeOnce(const Observations& obs, const AnalyzeOptions& opt, AnalysisResult& out) {
  PhaseTimer timer(opt);
  timer.report("fit the model");
  out = AnalysisResult{};
  out.samples = obs.size();
  out.pulsesPerRev = obs.pulsesPerRev;
  out.tsSec = obs.tsSec;
  out.hasRef = obs.hasRef();
  std::string err;
  auto terms = userTerms(opt, err);
  if (!err.empty()) {
    return err;
  }
  auto current = std::make_unique<Engine>(obs);
  current->setTerms(std::move(terms));
  current->fitAll();
  markWarm(*current);
  timer.mark("fit the model");
  Evaluation ev = current->evaluate(true);
  timer.mark("evaluate");
  out.model = termNames(*current);
  out.initial = ev;
  out.initialDof = current->degreesOfFreedom();
  for (const auto& t : current->terms()) {
    for (const auto& p : t->fitted(*current)) {
      out.initialParams.push_back(p);
    }
  }
  out.where = locate(obs, ev);
  out.t = obs.t;
  out.counts.assign(obs.counts.begin(), obs.counts.end());
  out.predictedInitial = ev.predicted;
  out.nllInitial = ev.nll;
  out.failure = modelFails(ev);

  const std::size_t n = obs.size();
  if (opt.diagnose) {
    // a long log screens the candidates on a central block, then refits the best on all of it
    const bool screen = n > opt.screenAboveSamples && n > opt.screenSamples;
    std::map<std::string, HalfCost> costs;  // what each candidate's fits took so far (scheduling only)
    for (int stepNo = 0; stepNo < opt.maxSteps; ++stepNo) {
      Step step;
      step.model = termNames(*current);
      step.errorBefore = ev.meanNll;
      step.outsideBefore = ev.outsideFraction;
      step.noiseFloorBefore = ev.noiseFloor;
      std::unique_ptr<Engine> screenEngine;
      Evaluation screenEval;
      if (screen) {
        const std::size_t first = screenBlockStart(ev, 0, n, opt.screenSamples);
        screenEngine = std::make_unique<Engine>(obs.slice(first, opt.screenSamples));
        screenEngine->setTerms(current->cloneTerms());
        timer.report("step " + std::to_string(stepNo + 1) + ": fit the screen block");
        screenEngine->fitAll();
        markWarm(*screenEngine);
        screenEval = screenEngine->evaluate(false);
        timer.mark("screen block: fit");
      }
      const Engine& base = screen ? *screenEngine : *current;
      const Evaluation& baseEval = screen ? screenEval : ev;
      std::vector<const effects::Effect*> todo;
      for (const effects::Effect* e : effects::allEffects()) {
        bool present = false;
        for (const auto& name : step.model) {
          present = present || name == e->name();
        }
        if (!present && e->makeTerm()) {
          todo.push_back(e);
        }
      }
      // the candidates are independent (each fits its own copy of the model): try them on all
      // cores; the results do not depend on the order or the number of threads
      auto tryAll = [&](const Engine& on, const Evaluation& onEval, const std::vector<const effects::Effect*>& list,
                        std::vector<Tried>& tried, const std::string& phase) {
        std::atomic<std::size_t> finished{0};
        const double phaseStart = timer.elapsed();
        timer.report(phase, "", 0, list.size(), phaseStart);
        std::vector<CandidateFit> fits;
        for (const effects::Effect* e : list) {
          fits.push_back(planCandidate(on, onEval, e, false));
        }
        runCandidateFits(fits, candidateThreads(opt), costs, [&](std::size_t i, double sec) {
          if (opt.timing) {
            std::fprintf(stderr, "timing:   candidate %-18s %8.3f s\n", list[i]->name().c_str(), sec);
          }
          timer.report(phase, list[i]->name(), finished.fetch_add(1) + 1, list.size(), phaseStart);
        });
        for (std::size_t i = 0; i < list.size(); ++i) {
          tried[i] = finishCandidate(fits[i]);
        }
        timer.mark("candidates");
      };
      const std::string stepName = "step " + std::to_string(stepNo + 1);
      // A long log first tries every candidate on a small central block (prescreen): only the
      // most promising go on to the screen block, the others are reported with the small block's
      // figures (scaled like the screen's). Ranked by log-likelihood gain per sample, not BIC, so a
      // many-parameter effect (nonuniformity) is not dropped for its penalty on a short block.
      std::vector<Tried> pruned;
      if (screen && n > kPrescreenAboveSamples && todo.size() > kPrescreenKeep) {
        const std::size_t nPre = std::min(kPrescreenSamples, opt.screenSamples);
        const std::size_t screenFirst = screenBlockStart(ev, 0, n, opt.screenSamples);
        Engine pre(obs.slice(screenBlockStart(ev, screenFirst, opt.screenSamples, nPre), nPre));
        pre.setTerms(current->cloneTerms());
        pre.fitAll();
        markWarm(pre);
        const Evaluation preEval = pre.evaluate(false);
        std::vector<Tried> preTried(todo.size());
        tryAll(pre, preEval, todo, preTried, stepName + ": candidates (prescreen block)");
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
        for (std::size_t r = 0; r < order.size(); ++r) {
          const std::size_t i = order[r];
          if (r < kPrescreenKeep || (bestGain > 0.0 && gain[i] >= kPrescreenGainFraction * bestGain)) {
            kept.push_back(todo[i]);
          } else {
            Tried t = std::move(preTried[i]);
            t.c.deltaBic = scaleScreenedDeltaBic(t.c.deltaBic, t.c.extraDof, nPre, n);
            t.c.screened = true;
            pruned.push_back(std::move(t));
          }
        }
        // the kept ones in the library's order, as without the prescreen
        std::stable_sort(kept.begin(), kept.end(), [](const effects::Effect* a, const effects::Effect* b) {
          return registryIndex(a->name()) < registryIndex(b->name());
        });
        todo = std::move(kept);
      }
      std::vector<Tried> tried(todo.size());
      tryAll(base, baseEval, todo, tried, stepName + ": candidates" + (screen ? " (screen block)" : ""));
      std::stable_sort(tried.begin(), tried.end(),
                       [](const Tried& a, const Tried& b) { return a.c.deltaBic > b.c.deltaBic; });
      // candidates within one unit of delta BIC are tied (no evidence either way): keep the
      // library's order between them, so a tie always reads the same
      for (std::size_t i = 1; i < tried.size(); ++i) {
        for (std::size_t j = i; j > 0 && tried[j - 1].c.deltaBic - tried[j].c.deltaBic < 1.0 &&
                                registryIndex(tried[j].c.effect) < registryIndex(tried[j - 1].c.effect);
             --j) {
          std::swap(tried[j - 1], tried[j]);
        }
      }
      if (screen) {
        // The screen's delta BIC scales with the log's length (the same evidence per sample):
        // report every candidate on the whole log's scale, then refit the most promising on the
        // whole log (the runner-up too when the screen cannot separate them).
        const double scaleUp = static_cast<double>(n) / static_cast<double>(opt.screenSamples);
        for (Tried& t : tried) {
          // A gain on the block that fitting the candidate's parameters to noise gives (the
          // likelihood-ratio test) is no evidence, however large it looks scaled by N / block:
          // such a candidate is not refitted on the whole log (refit_evidence.hpp)
          const double pBlock = blockGainPValue(t.c.deltaBic, t.c.extraDof, opt.screenSamples);
          t.c.deltaBic = scaleScreenedDeltaBic(t.c.deltaBic, t.c.extraDof, opt.screenSamples, n);
          t.c.screened = true;
          t.c.blockNoise = t.c.identifiable && t.engine && !(pBlock < kRefitEvidenceP);
          if (t.c.blockNoise && t.c.deltaBic > 0.0) {
            std::ostringstream o;
            o.precision(3);
            o << (step.note.empty() ? "" : "; ") << t.c.effect << "'s delta BIC of " << t.c.deltaBic
              << " is its gain on the " << opt.screenSamples << "-sample screen block scaled to the whole log, "
              << "but on the block that gain is what fitting " << t.c.extraDof
              << " parameter(s) to noise gives (likelihood-ratio test p = " << pBlock << ", evidence needs p < "
              << kRefitEvidenceP << "): it was not refitted on the whole log";
            step.note += o.str();
          }
        }
        for (Tried& t : pruned) {
          tried.push_back(std::move(t));  // already on the whole log's scale
        }
        std::stable_sort(tried.begin(), tried.end(),
                         [](const Tried& a, const Tried& b) { return a.c.deltaBic > b.c.deltaBic; });
        std::size_t refit = 0;
        std::vector<std::size_t> eligible;  // candidates whose gain on the block is evidence, best first
        for (std::size_t i = 0; i < tried.size(); ++i) {
          if (!tried[i].c.blockNoise) {
            eligible.push_back(i);
          }
        }
        // the runner-up is compared with the best's screened figure, not its refitted one: a
        // refitted figure is the whole log's, the runner-up's the block's scaled up, and where the
        // failure is heavier on the block than elsewhere the two differ by far more than the
        // candidates do (two jitters that fit the block equally, 2 000 apart on the whole log's
        // scale); and with the refitted figure when that is lower (a best whose whole-log fit
        // gains less than its block promised leaves room for the runner-up)
        const double bestScreened = eligible.empty() ? 0.0 : tried[eligible.front()].c.deltaBic;
        std::vector<double> eligibleBic;
        for (std::size_t r = 0; r < eligible.size() && r < 2; ++r) {
          eligibleBic.push_back(tried[eligible[r]].c.deltaBic);
        }
        const double margin = 2.0 * opt.acceptDeltaBic * scaleUp;
        const WholeLogRefits plan = planWholeLogRefits(eligibleBic, margin);
        // the refits in one batch are independent (each fits its own copy of the whole log's
        // model, and each half of each is deterministic): on the threads together, their results
        // the same as one after the other
        auto refitBatch = [&](const std::vector<std::size_t>& batch) {
          std::string what;
          std::vector<CandidateFit> fits;
          for (std::size_t k = 0; k < batch.size(); ++k) {
            const Tried& t = tried[eligible[batch[k]]];
            what += (k == 0 ? "" : " and ") + t.c.effect;
            // its warm and fresh halves are independent too. The fresh half (a cold structure fit
            // of the whole log, the refit's largest cost on a long log) only when it was strictly
            // better on the block: the block is a part of the same log
            fits.push_back(planCandidate(*current, ev, effects::findEffect(t.c.effect), true));
            fits.back().needFresh = fits.back().needFresh && t.freshWon;
          }
          timer.report("step " + std::to_string(stepNo + 1) + ": refit " + what + " on the whole log");
          runCandidateFits(fits, candidateThreads(opt), costs, [&](std::size_t k, double sec) {
            if (opt.timing) {
              std::fprintf(stderr, "timing:   refit %-22s %8.3f s\n", fits[k].effect->name().c_str(), sec);
            }
          });
          for (std::size_t k = 0; k < batch.size(); ++k) {
            tried[eligible[batch[k]]] = finishCandidate(fits[k]);
          }
          refit += batch.size();
          timer.mark("refit on the whole log");
        };
        if (!plan.together.empty()) {
          refitBatch(plan.together);
        }
        if (plan.runnerUpAfter &&
            runnerUpInReach(bestScreened, tried[eligible[0]].c.deltaBic, tried[eligible[1]].c.deltaBic, margin)) {
          refitBatch({1});
        }
        // the refitted ones first (the whole log's figures), then the screened ones as they were
        std::stable_partition(tried.begin(), tried.end(), [](const Tried& t) { return !t.c.screened; });
        std::stable_sort(tried.begin(),
                         tried.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(refit, tried.size())),
                         [](const Tried& a, const Tried& b) { return a.c.deltaBic > b.c.deltaBic; });
      }
      if (tried.empty()) {
        break;
      }
      if (stepNo == 0) {
        out.errorAfter = tried.front().c.error;
      }
      // The best candidate whose claims hold is accepted: a slip channel or a jitter that calls the
      // failure random is tested against where the log's slips and errors fall (checkClaims).
      // A candidate's fit refits the whole model (the accepted terms refined about their values):
      // part of its gain can be that refit's, not its own. So the model refitted alone, the same
      // way, is the baseline an accepted candidate must beat (ownGainNote); it is fitted once, when
      // the first candidate that could be accepted is met, and only for a model with terms.
      std::unique_ptr<Engine> refitted;
      Evaluation refittedEval;
      bool refitDone = false;
      std::size_t chosen = 0;
      bool accept = false;
      for (std::size_t i = 0; i < tried.size(); ++i) {
        Tried& t = tried[i];
        if (!(t.c.deltaBic > opt.acceptDeltaBic) || !t.engine) {
          break;
        }
        if (t.c.blockNoise) {
          continue;  // no evidence on the block (the step's note says so)
        }
        if (t.engine->observations().size() == n && !current->terms().empty()) {
          if (!refitDone) {
            refitDone = true;
            timer.report(stepName + ": refit the model without a new effect");
            // the better of the model refined and fitted afresh (own_gain.hpp)
            Baseline b = fitBaseline(*current);
            refitted = std::move(b.engine);
            refittedEval = std::move(b.eval);
            timer.mark("refit without a new effect");
          }
          if (ownGainTooSmall(*current, ev, *refitted, refittedEval, t, opt.acceptDeltaBic)) {
            continue;
          }
        }
        checkClaims(*t.engine, t.eval, t.c);
        if (!t.c.claimCheck.empty()) {
          t.c.evidence += " [" + t.c.claimCheck + "]";
        }
        if (t.c.contradicted) {
          continue;
        }
        chosen = i;
        accept = t.engine->observations().size() == n && (out.failure || stepNo > 0);
        break;
      }
      for (std::size_t i = 0; i < tried.size(); ++i) {
        if (tried[i].c.notOwnGain) {
          std::ostringstream o;
          o.precision(4);
          o << (step.note.empty() ? "" : "; ") << tried[i].c.effect << " gains delta BIC " << tried[i].c.deltaBic
            << " but only " << tried[i].c.ownDeltaBic
            << " against the model refitted without it: the gain is the refit's, not the effect's (see its evidence)";
          step.note += o.str();
        }
        if (!tried[i].c.contradicted) {
          continue;
        }
        std::ostringstream o;
        o.precision(4);
        o << (step.note.empty() ? "" : "; ") << tried[i].c.effect << " gains delta BIC " << tried[i].c.deltaBic
          << " but is not accepted: its claim that the failure is random is contradicted by the log (see its evidence)";
        step.note += o.str();
      }
      for (Tried& t : tried) {
        step.candidates.push_back(t.c);
      }
      Tried& best = tried[chosen];
      if (tried.size() > 1 && chosen == 0) {
        const Candidate& second = tried[1].c;
        if (!second.blockNoise && second.deltaBic > opt.acceptDeltaBic &&
            best.c.deltaBic - second.deltaBic < opt.acceptDeltaBic) {
          std::ostringstream o;
          o << best.c.effect << " and " << second.effect << " explain the data almost equally well (delta BIC "
            << best.c.deltaBic << " vs " << second.deltaBic << ")";
          step.note = o.str();
        }
        // a candidate that needs more parameters but predicts the counts far better (a
        // misplacement pattern against a jitter on a short log): BIC's verdict, said plainly
        for (std::size_t i = 1; i < tried.size(); ++i) {
          const Candidate& c = tried[i].c;
          if (!c.blockNoise && c.deltaBic > opt.acceptDeltaBic && c.extraDof > best.c.extraDof &&
              c.error < 0.5 * best.c.error && best.c.error > 1e-3) {
            std::ostringstream o;
            o << (step.note.empty() ? "" : "; ") << c.effect << " predicts the counts better (error " << c.error
              << " vs " << best.c.error << ") but needs " << c.extraDof << " parameters against " << best.c.extraDof
              << ": BIC prefers " << best.c.effect
              << " on this log; a longer log decides (each parameter costs ln(samples)/2 nats)";
            step.note += o.str();
            break;
          }
        }
      }
      if (!accept && refitted && refittedEval.meanNll < ev.meanNll) {
        // the model's own refit is better than its earlier fit: that improvement is kept (it adds
        // no effect and no parameter)
        std::ostringstream o;
        o.precision(4);
        o << (step.note.empty() ? "" : "; ") << "the model refitted without a new effect gains delta BIC "
          << 2.0 * static_cast<double>(n) * (ev.meanNll - refittedEval.meanNll) << " (error " << ev.meanNll << " -> "
          << refittedEval.meanNll << "): its earlier fit had not reached the optimum; the refitted model is kept";
        step.note += o.str();
        current = std::move(refitted);
        markWarm(*current);
        ev = refittedEval;
      }
      if (!accept) {
        step.errorAfter = ev.meanNll;
        step.outsideAfter = ev.outsideFraction;
        step.noiseFloorAfter = ev.noiseFloor;
        out.steps.push_back(step);
        break;
      }
      // candidates the log cannot tell apart from the accepted one (their claims and own gains
      // checked the same way): the verdict names them beside it, with the evidence between them
      for (std::size_t i = 0; i < tried.size(); ++i) {
        Tried& t = tried[i];
        if (i == chosen || !t.engine || t.engine->observations().size() != n || t.c.notOwnGain ||
            !(t.c.deltaBic > opt.acceptDeltaBic) || !(best.c.deltaBic - t.c.deltaBic < opt.acceptDeltaBic)) {
          continue;
        }
        if (refitted && ownGainTooSmall(*current, ev, *refitted, refittedEval, t, opt.acceptDeltaBic)) {
          step.candidates[i].evidence = t.c.evidence;
          step.candidates[i].notOwnGain = true;
          continue;
        }
        if (t.c.claimCheck.empty()) {
          checkClaims(*t.engine, t.eval, t.c);
          if (!t.c.claimCheck.empty()) {
            t.c.evidence += " [" + t.c.claimCheck + "]";
          }
          step.candidates[i] = t.c;
        }
        if (!t.c.contradicted) {
          std::ostringstream o;
          o.precision(5);
          o << t.c.effect << " (delta BIC " << t.c.deltaBic << " against " << best.c.effect << "'s " << best.c.deltaBic
            << ")";
          step.aliases.push_back(t.c.effect);
          step.aliasText.push_back(o.str());
        }
      }
      step.candidates[chosen].accepted = true;
      step.added = best.c.effect;
      current = std::move(best.engine);
      markWarm(*current);
      ev = best.eval.noiseFloor >= 0.0 ? best.eval : current->evaluate(true);
      timer.mark("evaluate the new model");
      step.errorAfter = ev.meanNll;
      step.outsideAfter = ev.outsideFraction;
      step.noiseFloorAfter = ev.noiseFloor;
      out.steps.push_back(step);
      if (out.missingEffect.empty()) {
        out.missingEffect = step.added;
      }
      if (excess(ev) < 0.005 && ev.outsideFraction < 0.001 && ev.meanNll < 0.02) {
        break;  // at a deterministic model's noise floor: nothing left to explain
      }
      // at a stochastic model's floor another step still runs: a jitter or a loss rate can
      // absorb a deterministic pattern (a misplacement) that a second effect then explains
    }
  }
  out.final = ev;
  out.finalDof = current->degreesOfFreedom();
  out.finalModel = termNames(*current);
  for (const auto& t : current->terms()) {
    out.finalParams.emplace_back(t->effect().name(), t->fitted(*current));
  }
  out.whereFinal = locate(obs, ev);
  timer.mark("locate");
  out.predictedFinal = ev.predicted;
  out.nllFinal = ev.nll;
  out.speedRpmFinal = ev.speedRpm;
  out.speed = speedCheck(obs, ev, thetaEOf(*current));
  bool hasOffsets = false;
  for (const auto& t : current->terms()) {
    if (!hasOffsets && placesPulses(*t)) {
      hasOffsets = true;
      out.offsetsEffect = t->effect().name();
    }
  }
  if (hasOffsets) {
    const double spacing = 360.0 / obs.pulsesPerRev;
    for (std::size_t k = 0; k < current->offsets().size(); ++k) {
      out.offsetsDeg.push_back(current->offsets()[k] * spacing);
      const double e = current->offsetErrors()[k];
      out.offsetErrDeg.push_back(e >= 0.0 ? e * spacing : -1.0);
    }
  }

  // verdict
  std::ostringstream v;
  v.precision(4);
  const double initialExcess = excess(out.initial);
  const double finalExcess = excess(out.final);
  if (!out.failure) {
    v << "the model (" << names(out.model) << ") already explains the log: error " << out.initial.meanNll
      << " nats/sample at its noise floor " << out.initial.noiseFloor
      << "; no effect is missing (an effect that changes no count, or too few, at this speed and length, such "
         "as a counter that never reaches its wrap or a jitter far below a pulse spacing, is not detectable in "
         "this log)";
    if (opt.diagnose && !out.steps.empty() && !out.steps.front().candidates.empty()) {
      v << " (best candidate " << out.steps.front().candidates.front().effect << ", delta BIC "
        << out.steps.front().candidates.front().deltaBic << ", not needed)";
    }
    out.explained = false;
  } else if (!opt.diagnose) {
    v << "the model (" << names(out.model) << ") does not explain the log: error " << out.initial.meanNll
      << " nats/sample against a noise floor of " << out.initial.noiseFloor << "; run with --diagnose";
  } else if (out.missingEffect.empty()) {
    std::string rejected;
    for (const Step& st : out.steps) {
      for (const Candidate& c : st.candidates) {
        if (c.contradicted) {
          rejected += (rejected.empty() ? "" : ", ") + c.effect;
        }
      }
    }
    std::string refitOnly;
    for (const Step& st : out.steps) {
      for (const Candidate& c : st.candidates) {
        if (c.notOwnGain) {
          refitOnly += (refitOnly.empty() ? "" : ", ") + c.effect;
        }
      }
    }
    if (rejected.empty() && !refitOnly.empty()) {
      v << "no candidate effect explains the failure: " << refitOnly << " gain delta BIC above " << opt.acceptDeltaBic
        << " only by refitting the model's other terms, not by their own (see the evidence). Where the residual "
           "lives: "
        << out.whereFinal.summary;
    } else if (!rejected.empty()) {
      v << "no library effect explains the failure: " << rejected
        << " would lower the error but call it random, and the log contradicts that (see the evidence); the "
           "missing effect is not in the library, or a library effect's fit did not find it (each candidate's "
           "figures are in the diagnosis). Where the residual lives: "
        << out.whereFinal.summary;
    } else {
      v << "no candidate effect explains the failure (best: "
        << (out.steps.empty() || out.steps.front().candidates.empty() ? std::string("none")
                                                                      : out.steps.front().candidates.front().effect)
        << ", delta BIC below " << opt.acceptDeltaBic << "); the missing effect is not in the library, or it shows "
        << "in too few samples of this log for a candidate's gain to be strong evidence ("
        << static_cast<long long>(std::llround(out.initial.outsideFraction * static_cast<double>(n)))
        << " samples outside the predicted set). Where the residual lives: " << out.whereFinal.summary;
    }
    out.explained = false;
  } else {
    out.explained = finalExcess <= std::max(0.1 * initialExcess, 0.01);
    v << "missing effect: ";
    bool firstAdded = true;
    for (const Step& st : out.steps) {
      if (st.added.empty()) {
        continue;
      }
      v << (firstAdded ? "" : ", then ") << st.added;
      firstAdded = false;
      if (!st.aliasText.empty()) {
        // no silent pick: an effect the log cannot tell from the accepted one is named beside it
        v << " (or ";
        for (std::size_t k = 0; k < st.aliasText.size(); ++k) {
          v << (k == 0 ? "" : " or ") << st.aliasText[k];
        }
        v << ": this log cannot tell them apart, the evidence between them is below the " << opt.acceptDeltaBic
          << " of delta BIC that strong evidence needs; " << st.added << " is named first only for its higher "
          << "figure or its place in the library's order)";
      }
    }
    v << "; error " << out.initial.meanNll << " -> " << out.final.meanNll << " nats/sample (noise floor "
      << out.final.noiseFloor << ")";
    // LOCATE on what is left: structure there means the model is not the whole story
    std::string left;
    for (const StructureTest& t : out.whereFinal.tests) {
      if (t.structured && t.structuredNats > kMaterialStructureNats) {
        std::ostringstream o;
        o.precision(3);
        o << "by " << t.breakdown << " (" << structureFigure(t) << ", " << t.structuredNats
          << " nats/sample above the mean)";
        left += (left.empty() ? "" : ", ") + o.str();
      }
    }
    // a jitter whose sigma is a large part of a pulse spacing may stand in for a deterministic
    // pattern the library does not have: said, but it does not decide (kImplausibleJitterSpacings)
    std::string standIn;
    const double spacingDeg = 360.0 / obs.pulsesPerRev;
    for (const auto& [name, ps] : out.finalParams) {
      for (const auto& p : ps) {
        if (p.key == "sigma_angle" && p.value > kImplausibleJitterSpacings * spacingDeg) {
          std::ostringstream o;
          o.precision(3);
          o << name << "'s sigma of " << p.value << " deg is " << p.value / spacingDeg
            << " of a pulse spacing, more than the timing noise of a tacho pickup or an OBC timer usually is: "
               "if the hardware cannot be this noisy, the jitter stands in for a pattern the library does not have";
          standIn += (standIn.empty() ? "" : "; ") + o.str();
        }
      }
    }
    if (!left.empty()) {
      out.explained = false;
      v << "; NOT explained: structure remains in what is left, " << left << " (LOCATE again, below)";
    } else if (!out.explained) {
      v << "; part of the failure remains unexplained";
    }
    if (!standIn.empty()) {
      v << "; caution: " << standIn;
    }
    out.jitterCaution = standIn;
  }
  out.verdict = v.str();
  return "";
}

}  // namespace

}  // namespace rwtacho::analysis
