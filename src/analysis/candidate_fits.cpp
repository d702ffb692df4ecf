#include "candidate_fits.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

#include "diagnosis_figures.hpp"
#include "fit_threads.hpp"
#include "fresh_start.hpp"

namespace rwtacho::analysis {

CandidateFit planCandidate(const Engine& current, const Evaluation& currentEval, const effects::Effect* e,
                           bool withNoiseFloor) {
  CandidateFit f;
  f.current = &current;
  f.currentEval = &currentEval;
  f.effect = e;
  f.withNoiseFloor = withNoiseFloor;
  f.identifiable = e->makeTerm()->identifiable(current);
  // When the current model's path is full of slips its own channels do not explain, or the model
  // predicts almost nothing, its fitted state is a poor start for a candidate (missed pulses, a
  // counter wrap, a debounce): fit that candidate from scratch as well and keep the better.
  // A candidate whose own fit starts every trial cold gains nothing from a second start when no
  // other term is fitted beside it.
  bool othersFree = false;
  for (const auto& t : current.terms()) {
    othersFree = othersFree || !(t->fixed() || t->fittedByStructure());
  }
  const bool startsCold = e->makeTerm()->fitStartsCold() && !othersFree;
  f.needFresh = f.identifiable && !startsCold && needsFreshStart(currentEval);
  return f;
}

void fitWarm(CandidateFit& f) {
  auto terms = f.current->cloneTerms();
  terms.push_back(f.effect->makeTerm());
  f.warm = f.current->fork(std::move(terms));
  f.warm->fitAll();
  f.warmEval = f.warm->evaluate(f.withNoiseFloor);
}

void fitFresh(CandidateFit& f) {
  f.fresh = std::make_unique<Engine>(f.current->observations());
  f.fresh->setTerms(f.current->cloneTerms());
  auto t2 = f.fresh->cloneTerms();
  t2.push_back(f.effect->makeTerm());
  f.fresh->setTerms(std::move(t2));
  f.fresh->fitAll();
  f.freshEval = f.fresh->evaluate(f.withNoiseFloor);
}

Tried finishCandidate(CandidateFit& f) {
  Tried out;
  out.c.effect = f.effect->name();
  const Engine& current = *f.current;
  const Evaluation& currentEval = *f.currentEval;
  if (!f.identifiable) {
    // nothing to fit: the log cannot show this effect (its delta BIC is the penalty alone)
    out.c.error = currentEval.meanNll;
    out.c.extraDof = 1;
    out.c.deltaBic = -std::log(static_cast<double>(std::max<std::size_t>(current.observations().size(), 2)));
    out.c.identifiable = false;
    out.c.evidence =
        "not identifiable in this log (e.g. a clock error needs ref_rpm: without it, it is the same as "
        "a slightly different speed)";
    return out;
  }
  out.c.fitsRun = (f.warm ? 1 : 0) + (f.fresh ? 1 : 0);
  std::unique_ptr<Engine> eng = std::move(f.warm);
  Evaluation ev = std::move(f.warmEval);
  if (f.fresh && f.freshEval.meanNll < ev.meanNll) {
    eng = std::move(f.fresh);
    ev = std::move(f.freshEval);
    out.freshWon = true;
  }
  f.fresh.reset();
  out.eval = ev;
  const std::size_t n = current.observations().size();
  const int dof0 = current.degreesOfFreedom();
  const int dof1 = eng->degreesOfFreedom();
  out.c.error = ev.meanNll;
  out.c.extraDof = dof1 - dof0;
  out.c.deltaBic = bic(currentEval, dof0, n) - bic(ev, dof1, n);
  const effects::ModelTerm& added = *eng->terms().back();
  out.c.identifiable = true;
  out.c.params = added.fitted(*eng);
  out.c.evidence = added.evidence(*eng);
  out.engine = std::move(eng);
  return out;
}

void runCandidateFits(std::vector<CandidateFit>& fits, unsigned threads, std::map<std::string, HalfCost>& costs,
                      const std::function<void(std::size_t, double)>& onDone) {
  struct Job {
    std::size_t fit;
    bool fresh;
    double estimate;
  };
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const CandidateFit& f = fits[i];
    const double n = static_cast<double>(f.current->observations().size());
    const HalfCost known = costs.count(f.effect->name()) != 0 ? costs[f.effect->name()] : HalfCost{};
    if (f.identifiable) {
      jobs.push_back({i, false, known.warm >= 0.0 ? known.warm * n : INFINITY});
    }
    if (f.needFresh) {
      jobs.push_back({i, true, known.fresh >= 0.0 ? known.fresh * n : INFINITY});
    }
  }
  std::stable_sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.estimate > b.estimate; });
  std::vector<int> left(fits.size(), 0);
  std::vector<double> spent(fits.size(), 0.0);
  for (const Job& j : jobs) {
    ++left[j.fit];
  }
  std::mutex lock;
  // the fit threads (fit_threads.cpp): a thread with no job left runs the halves a running fit hands
  // over (the jitter's cold start), so the thread count bounds every fit running at once
  runJobs(
      jobs.size(), threads,
      [&](std::size_t k) {
        const Job& j = jobs[k];
        if (j.fresh) {
          fitFresh(fits[j.fit]);
        } else {
          fitWarm(fits[j.fit]);
        }
      },
      [&](std::size_t k, double sec) {
        const Job& j = jobs[k];
        CandidateFit& f = fits[j.fit];
        bool done = false;
        double total = 0.0;
        {
          const std::lock_guard<std::mutex> g(lock);
          HalfCost& c = costs[f.effect->name()];
          (j.fresh ? c.fresh : c.warm) =
              sec / static_cast<double>(std::max<std::size_t>(f.current->observations().size(), 1));
          spent[j.fit] += sec;
          done = --left[j.fit] == 0;
          total = spent[j.fit];
        }
        if (done) {
          onDone(j.fit, total);
        }
      });
  for (std::size_t i = 0; i < fits.size(); ++i) {
    if (!fits[i].identifiable) {
      onDone(i, 0.0);
    }
  }
}

unsigned candidateThreads(const AnalyzeOptions& opt) {
  const unsigned cores = std::max(1U, std::thread::hardware_concurrency());
  return opt.threads == 0 ? cores : opt.threads;
}

}  // namespace rwtacho::analysis
