#include "own_gain.hpp"

#include <cmath>
#include <sstream>

#include "diagnosis_figures.hpp"

namespace rwtacho::analysis {

void refitBaseline(Engine& e) {
  e.fitAll();
  double ll = e.logLikelihood();
  for (int i = 1; i < kBaselineRounds; ++i) {
    e.fitAll();
    const double next = e.logLikelihood();
    if (!(next > ll + kBaselineRoundGain * std::fabs(ll))) {
      break;
    }
    ll = next;
  }
}

Baseline fitBaseline(const Engine& current) {
  Baseline b;
  b.engine = current.fork(current.cloneTerms());
  refitBaseline(*b.engine);
  b.eval = b.engine->evaluate(true);
  auto fresh = std::make_unique<Engine>(current.observations());
  auto cold = current.cloneTerms();
  for (auto& term : cold) {
    term->setWarm(0);
  }
  fresh->setTerms(std::move(cold));
  refitBaseline(*fresh);
  Evaluation freshEval = fresh->evaluate(true);
  if (freshEval.meanNll < b.eval.meanNll) {
    b.engine = std::move(fresh);
    b.eval = std::move(freshEval);
  }
  return b;
}

bool ownGainTooSmall(const Engine& current, const Evaluation& currentEval, const Engine& refitted,
                     const Evaluation& refittedEval, Tried& t, double acceptDeltaBic) {
  const std::size_t n = current.observations().size();
  const double own = bic(refittedEval, refitted.degreesOfFreedom(), n) - bic(t.eval, t.engine->degreesOfFreedom(), n);
  const double shared =
      bic(currentEval, current.degreesOfFreedom(), n) - bic(refittedEval, refitted.degreesOfFreedom(), n);
  t.c.ownDeltaBic = own;
  if (own > acceptDeltaBic) {
    return false;
  }
  std::ostringstream o;
  o.precision(4);
  o << " [its own gain is too small: the model refitted without it gains delta BIC " << shared
    << " by itself, and against that refit " << t.c.effect << " gains " << own << " (needed: more than "
    << acceptDeltaBic << "); its delta BIC of " << t.c.deltaBic
    << " is the refit's, not evidence for the effect, so it is not accepted]";
  t.c.evidence += o.str();
  t.c.notOwnGain = true;
  return true;
}

}  // namespace rwtacho::analysis
