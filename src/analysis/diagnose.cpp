#include "rwtacho/analysis/diagnose.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <utility>

#include "acceptance.hpp"
#include "candidate_ranking.hpp"
#include "diagnosis_figures.hpp"
#include "diagnosis_run.hpp"
#include "phase_timer.hpp"
#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/model_term.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/model/equations.hpp"
#include "term_slots.hpp"
#include "verdict.hpp"

namespace rwtacho::analysis {

namespace {

/// A step that leaves the model at a deterministic model's noise floor ends the diagnosis: its
/// excess below kFloorExcessNats, its counts outside the predicted set below kFloorOutsideFraction
/// and its error below kFloorErrorNats. At a stochastic model's floor another step still runs: a
/// jitter or a loss rate can absorb a deterministic pattern (a misplacement) that a second effect
/// then explains.
constexpr double kFloorExcessNats = 0.005;
constexpr double kFloorOutsideFraction = 0.001;
constexpr double kFloorErrorNats = 0.02;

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

/// The user's model (AnalyzeOptions::userEffects) fitted to the log and evaluated with its noise floor.
std::string fitUserModel(const Observations& obs, const AnalyzeOptions& opt, PhaseTimer& timer, FittedModel& m) {
  std::string err;
  auto terms = userTerms(opt, err);
  if (!err.empty()) {
    return err;
  }
  m.engine = std::make_unique<Engine>(obs);
  m.engine->setTerms(std::move(terms));
  m.engine->fitAll();
  markWarm(*m.engine);
  timer.mark("fit the model");
  m.ev = m.engine->evaluate(true);
  timer.mark("evaluate");
  return "";
}

/// The model compared, before the diagnosis: its figures, where it fails, whether it fails.
void recordInitial(const Observations& obs, const FittedModel& m, AnalysisResult& out) {
  out.model = termNames(*m.engine);
  out.initial = m.ev;
  out.initialDof = m.engine->degreesOfFreedom();
  for (const auto& t : m.engine->terms()) {
    for (const auto& p : t->fitted(*m.engine)) {
      out.initialParams.push_back(p);
    }
  }
  out.where = locate(obs, m.ev);
  out.t = obs.t;
  out.counts.assign(obs.counts.begin(), obs.counts.end());
  out.predictedInitial = m.ev.predicted;
  out.nllInitial = m.ev.nll;
  out.failure = modelFails(m.ev);
}

/// The model's figures after a step (the step's last fields).
void closeStep(const Evaluation& ev, Step& step) {
  step.errorAfter = ev.meanNll;
  step.outsideAfter = ev.outsideFraction;
  step.noiseFloorAfter = ev.noiseFloor;
}

/// One diagnosis step: the candidates tried and ranked (candidate_ranking.hpp), one accepted or
/// none (acceptance.hpp), the model moved on. Returns whether another step runs.
bool diagnosisStep(DiagnosisRun& run, FittedModel& m, int stepNo, AnalysisResult& out) {
  Step step;
  step.model = termNames(*m.engine);
  step.errorBefore = m.ev.meanNll;
  step.outsideBefore = m.ev.outsideFraction;
  step.noiseFloorBefore = m.ev.noiseFloor;
  std::vector<Tried> tried = rankCandidates(run, m, stepNo, step);
  if (tried.empty()) {
    return false;
  }
  if (stepNo == 0) {
    out.errorAfter = tried.front().c.error;
  }
  // The best candidate whose own gain and claims hold is accepted (a slip channel or a jitter that
  // calls the failure random is tested against where the log's slips and errors fall)
  Acceptance a = chooseCandidate(run, m, tried, out.failure, stepNo);
  noteRejected(tried, step);
  for (const Tried& t : tried) {
    step.candidates.push_back(t.c);
  }
  noteTies(run.opt, tried, a.chosen, step);
  keepBetterRefit(run, m, a, step);
  if (!a.accept) {
    closeStep(m.ev, step);
    out.steps.push_back(step);
    return false;
  }
  nameAliases(run, m, tried, a, step);
  Tried& best = tried[a.chosen];
  step.candidates[a.chosen].accepted = true;
  step.added = best.c.effect;
  m.engine = std::move(best.engine);
  markWarm(*m.engine);
  m.ev = best.eval.noiseFloor >= 0.0 ? best.eval : m.engine->evaluate(true);
  run.timer.mark("evaluate the new model");
  closeStep(m.ev, step);
  out.steps.push_back(step);
  if (out.missingEffect.empty()) {
    out.missingEffect = step.added;
  }
  return !(excess(m.ev) < kFloorExcessNats && m.ev.outsideFraction < kFloorOutsideFraction &&
           m.ev.meanNll < kFloorErrorNats);
}

/// The model the diagnosis ends with: its figures, LOCATE on what it leaves, the speed check,
/// the pulse offsets of a term that places the pulses.
void recordFinal(const Observations& obs, const FittedModel& m, PhaseTimer& timer, AnalysisResult& out) {
  const Engine& e = *m.engine;
  out.final = m.ev;
  out.finalDof = e.degreesOfFreedom();
  out.finalModel = termNames(e);
  for (const auto& t : e.terms()) {
    out.finalParams.emplace_back(t->effect().name(), t->fitted(e));
  }
  out.whereFinal = locate(obs, m.ev);
  timer.mark("locate");
  out.predictedFinal = m.ev.predicted;
  out.nllFinal = m.ev.nll;
  out.speedRpmFinal = m.ev.speedRpm;
  out.speed = speedCheck(obs, m.ev, thetaEOf(e));
  bool hasOffsets = false;
  for (const auto& t : e.terms()) {
    if (!hasOffsets && placesPulses(*t)) {
      hasOffsets = true;
      out.offsetsEffect = t->effect().name();
    }
  }
  if (hasOffsets) {
    const double spacing = 360.0 / obs.pulsesPerRev;
    for (std::size_t k = 0; k < e.offsets().size(); ++k) {
      out.offsetsDeg.push_back(e.offsets()[k] * spacing);
      const double err = e.offsetErrors()[k];
      out.offsetErrDeg.push_back(err >= 0.0 ? err * spacing : -1.0);
    }
  }
}

/// One diagnosis of the log as it is (analyze() may run a second one without ref_rpm).
std::string analyzeOnce(const Observations& obs, const AnalyzeOptions& opt, AnalysisResult& out) {
  PhaseTimer timer(opt);
  timer.report("fit the model");
  out = AnalysisResult{};
  out.samples = obs.size();
  out.pulsesPerRev = obs.pulsesPerRev;
  out.tsSec = obs.tsSec;
  out.hasRef = obs.hasRef();
  FittedModel m;
  const std::string err = fitUserModel(obs, opt, timer, m);
  if (!err.empty()) {
    return err;
  }
  recordInitial(obs, m, out);
  if (opt.diagnose) {
    DiagnosisRun run(obs, opt, timer);
    for (int stepNo = 0; stepNo < opt.maxSteps; ++stepNo) {
      if (!diagnosisStep(run, m, stepNo, out)) {
        break;
      }
    }
  }
  recordFinal(obs, m, timer, out);
  wordVerdict(opt, out);
  return "";
}

/// Why the diagnosis runs a second time from the counts alone (analyze()).
std::string rerunReason(const AnalysisResult& out, std::size_t accepted) {
  std::ostringstream o;
  o << "with ref_rpm the diagnosis "
    << (out.explained ? "needed " + std::to_string(accepted) + " effects"
                      : std::string(accepted == 0 ? "accepted no effect" : "left the failure unexplained"))
    << ", which a reference that does not describe the wheel would also cause; the whole diagnosis ran a second "
       "time from the counts alone to compare";
  return o.str();
}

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
  rr.reason = rerunReason(out, accepted);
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
    o << "ref_rpm was not used: with it the best model is " << modelName(out.finalModel) << " (error "
      << out.final.meanNll << ", " << out.finalDof << " parameters), from the counts alone it is "
      << modelName(alt.finalModel) << " (error " << alt.final.meanNll << ", " << alt.finalDof
      << " parameters), better by BIC " << (bicRef - bicAlt)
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

}  // namespace rwtacho::analysis
