#include "acceptance.hpp"

#include <sstream>
#include <string>

#include "claim_checks.hpp"

namespace rwtacho::analysis {

namespace {

/// A candidate that predicts the counts this much better (its error below this fraction of the
/// best's) for more parameters gets a note.
constexpr double kMuchBetterErrorFraction = 0.5;
/// ... when the best's own error is above this (nats per sample): below it both are near exact.
constexpr double kLeastNotedError = 1e-3;

/// c's claims checked (checkClaims) and their figures added to its evidence.
void checkAndNote(Tried& t) {
  checkClaims(*t.engine, t.eval, t.c);
  if (!t.c.claimCheck.empty()) {
    t.c.evidence += " [" + t.c.claimCheck + "]";
  }
}

}  // namespace

Acceptance chooseCandidate(DiagnosisRun& run, const FittedModel& m, std::vector<Tried>& tried, bool failure,
                           int stepNo) {
  // A candidate's fit refits the whole model (the accepted terms refined about their values):
  // part of its gain can be that refit's, not its own. So the model refitted alone, the same way,
  // is the baseline an accepted candidate must beat.
  Acceptance a;
  bool refitDone = false;
  for (std::size_t i = 0; i < tried.size(); ++i) {
    Tried& t = tried[i];
    if (!(t.c.deltaBic > run.opt.acceptDeltaBic) || !t.engine) {
      break;
    }
    if (t.c.blockNoise) {
      continue;  // no evidence on the block (the step's note says so)
    }
    if (t.engine->observations().size() == run.n && !m.engine->terms().empty()) {
      if (!refitDone) {
        refitDone = true;
        run.timer.report(stepName(stepNo) + ": refit the model without a new effect");
        a.refitted = fitBaseline(*m.engine);
        run.timer.mark("refit without a new effect");
      }
      if (ownGainTooSmall(*m.engine, m.ev, *a.refitted.engine, a.refitted.eval, t, run.opt.acceptDeltaBic)) {
        continue;
      }
    }
    checkAndNote(t);
    if (t.c.contradicted) {
      continue;
    }
    a.chosen = i;
    a.accept = t.engine->observations().size() == run.n && (failure || stepNo > 0);
    break;
  }
  return a;
}

void noteRejected(const std::vector<Tried>& tried, Step& step) {
  for (const Tried& t : tried) {
    if (t.c.notOwnGain) {
      std::ostringstream o;
      o.precision(4);
      o << (step.note.empty() ? "" : "; ") << t.c.effect << " gains delta BIC " << t.c.deltaBic << " but only "
        << t.c.ownDeltaBic
        << " against the model refitted without it: the gain is the refit's, not the effect's (see its evidence)";
      step.note += o.str();
    }
    if (!t.c.contradicted) {
      continue;
    }
    std::ostringstream o;
    o.precision(4);
    o << (step.note.empty() ? "" : "; ") << t.c.effect << " gains delta BIC " << t.c.deltaBic
      << " but is not accepted: its claim that the failure is random is contradicted by the log (see its evidence)";
    step.note += o.str();
  }
}

void noteTies(const AnalyzeOptions& opt, const std::vector<Tried>& tried, std::size_t chosen, Step& step) {
  if (tried.size() <= 1 || chosen != 0) {
    return;
  }
  const Candidate& best = tried[chosen].c;
  const Candidate& second = tried[1].c;
  if (!second.blockNoise && second.deltaBic > opt.acceptDeltaBic &&
      best.deltaBic - second.deltaBic < opt.acceptDeltaBic) {
    std::ostringstream o;
    o << best.effect << " and " << second.effect << " explain the data almost equally well (delta BIC " << best.deltaBic
      << " vs " << second.deltaBic << ")";
    step.note = o.str();
  }
  // a candidate that needs more parameters but predicts the counts far better (a misplacement
  // pattern against a jitter on a short log): BIC's verdict, said plainly
  for (std::size_t i = 1; i < tried.size(); ++i) {
    const Candidate& c = tried[i].c;
    if (!c.blockNoise && c.deltaBic > opt.acceptDeltaBic && c.extraDof > best.extraDof &&
        c.error < kMuchBetterErrorFraction * best.error && best.error > kLeastNotedError) {
      std::ostringstream o;
      o << (step.note.empty() ? "" : "; ") << c.effect << " predicts the counts better (error " << c.error << " vs "
        << best.error << ") but needs " << c.extraDof << " parameters against " << best.extraDof << ": BIC prefers "
        << best.effect << " on this log; a longer log decides (each parameter costs ln(samples)/2 nats)";
      step.note += o.str();
      break;
    }
  }
}

void keepBetterRefit(DiagnosisRun& run, FittedModel& m, Acceptance& a, Step& step) {
  if (a.accept || !a.refitted.engine || !(a.refitted.eval.meanNll < m.ev.meanNll)) {
    return;
  }
  std::ostringstream o;
  o.precision(4);
  o << (step.note.empty() ? "" : "; ") << "the model refitted without a new effect gains delta BIC "
    << 2.0 * static_cast<double>(run.n) * (m.ev.meanNll - a.refitted.eval.meanNll) << " (error " << m.ev.meanNll
    << " -> " << a.refitted.eval.meanNll
    << "): its earlier fit had not reached the optimum; the refitted model is kept";
  step.note += o.str();
  m.engine = std::move(a.refitted.engine);
  markWarm(*m.engine);
  m.ev = a.refitted.eval;
}

void nameAliases(const DiagnosisRun& run, const FittedModel& m, std::vector<Tried>& tried, const Acceptance& a,
                 Step& step) {
  const double threshold = run.opt.acceptDeltaBic;
  const Candidate& best = tried[a.chosen].c;
  for (std::size_t i = 0; i < tried.size(); ++i) {
    Tried& t = tried[i];
    if (i == a.chosen || !t.engine || t.engine->observations().size() != run.n || t.c.notOwnGain ||
        !(t.c.deltaBic > threshold) || !(best.deltaBic - t.c.deltaBic < threshold)) {
      continue;
    }
    if (a.refitted.engine && ownGainTooSmall(*m.engine, m.ev, *a.refitted.engine, a.refitted.eval, t, threshold)) {
      step.candidates[i].evidence = t.c.evidence;
      step.candidates[i].notOwnGain = true;
      continue;
    }
    if (t.c.claimCheck.empty()) {
      checkAndNote(t);
      step.candidates[i] = t.c;
    }
    if (!t.c.contradicted) {
      std::ostringstream o;
      o.precision(5);
      o << t.c.effect << " (delta BIC " << t.c.deltaBic << " against " << best.effect << "'s " << best.deltaBic << ")";
      step.aliases.push_back(t.c.effect);
      step.aliasText.push_back(o.str());
    }
  }
}

}  // namespace rwtacho::analysis
