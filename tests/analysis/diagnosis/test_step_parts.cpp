// The parts of one diagnosis step that run alone (candidate_ranking.hpp, acceptance.hpp,
// verdict.hpp, phase_timer.hpp): the ranking's ties, the candidates of a step, the step's notes,
// the verdict's words from a result made by hand, the progress estimate. No fit: milliseconds.
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "acceptance.hpp"
#include "candidate_ranking.hpp"
#include "phase_timer.hpp"
#include "rwtacho/effects/registry.hpp"
#include "verdict.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

an::Tried tried(const std::string& effect, double deltaBic, double error = 0.1, int extraDof = 1) {
  an::Tried t;
  t.c.effect = effect;
  t.c.deltaBic = deltaBic;
  t.c.error = error;
  t.c.extraDof = extraDof;
  return t;
}

std::vector<std::string> order(const std::vector<an::Tried>& v) {
  std::vector<std::string> s;
  for (const auto& t : v) {
    s.push_back(t.c.effect);
  }
  return s;
}

}  // namespace

TEST(StepRanking, TiedCandidatesReadInTheLibrarysOrder) {
  // the first two effects in the library's order
  const std::string first = fx::allEffects()[0]->name();
  const std::string second = fx::allEffects()[1]->name();
  // second ahead of first by less than a unit of delta BIC: a tie, the library's order decides
  std::vector<an::Tried> v;
  v.push_back(tried(second, 100.5));
  v.push_back(tried(first, 100.0));
  v.push_back(tried("far_behind", 50.0));
  an::rankWithTies(v);
  EXPECT_EQ(order(v), (std::vector<std::string>{first, second, "far_behind"}));
  // ahead by more than the tie: the figure decides
  std::vector<an::Tried> w;
  w.push_back(tried(first, 100.0));
  w.push_back(tried(second, 101.5));
  an::rankWithTies(w);
  EXPECT_EQ(order(w), (std::vector<std::string>{second, first}));
}

TEST(StepRanking, TheCandidatesAreTheLibraryLessTheModel) {
  const std::vector<const fx::Effect*> all = an::candidatesFor({});
  const std::vector<const fx::Effect*> less = an::candidatesFor({"missed_pulses", "clock_drift"});
  EXPECT_EQ(less.size() + 2, all.size());
  for (const fx::Effect* e : less) {
    EXPECT_NE(e->name(), "missed_pulses");
    EXPECT_NE(e->name(), "clock_drift");
  }
}

TEST(StepNotes, ARunnerUpWithinTheThresholdIsSaidToExplainAsWell) {
  an::AnalyzeOptions opt;  // acceptDeltaBic 10
  an::Step step;
  std::vector<an::Tried> v;
  v.push_back(tried("missed_pulses", 100.0));
  v.push_back(tried("spurious_pulses", 95.0));
  an::noteTies(opt, v, 0, step);
  EXPECT_NE(step.note.find("missed_pulses and spurious_pulses explain the data almost equally well"), std::string::npos)
      << step.note;
  // a runner-up far behind, but predicting far better for more parameters: BIC's verdict said
  an::Step s2;
  std::vector<an::Tried> w;
  w.push_back(tried("sampling_jitter", 100.0, 0.2, 1));
  w.push_back(tried("nonuniformity", 60.0, 0.05, 17));
  an::noteTies(opt, w, 0, s2);
  EXPECT_EQ(s2.note.find("almost equally"), std::string::npos) << s2.note;
  EXPECT_NE(s2.note.find("nonuniformity predicts the counts better"), std::string::npos) << s2.note;
  // nothing said when the best was not the first (a rejected best)
  an::Step s3;
  an::noteTies(opt, v, 1, s3);
  EXPECT_TRUE(s3.note.empty()) << s3.note;
}

TEST(StepNotes, RejectedCandidatesAreNamedInTheNote) {
  an::Step step;
  std::vector<an::Tried> v;
  v.push_back(tried("spurious_pulses", 80.0));
  v.back().c.contradicted = true;
  v.push_back(tried("clock_drift", 40.0));
  v.back().c.notOwnGain = true;
  v.back().c.ownDeltaBic = 2.0;
  an::noteRejected(v, step);
  EXPECT_NE(step.note.find("spurious_pulses gains delta BIC 80 but is not accepted"), std::string::npos) << step.note;
  EXPECT_NE(step.note.find("; clock_drift gains delta BIC 40 but only 2 against the model refitted"), std::string::npos)
      << step.note;
}

namespace {

/// A result of a failing log on P 18 with one step that added `added` (or none).
an::AnalysisResult failing(const std::string& added) {
  an::AnalysisResult r;
  r.failure = true;
  r.pulsesPerRev = 18;
  r.samples = 1000;
  r.initial.meanNll = 0.5;
  r.initial.noiseFloor = 0.1;
  r.final.meanNll = 0.1;
  r.final.noiseFloor = 0.1;
  an::Step s;
  s.candidates.push_back(an::Candidate{});
  s.candidates.back().effect = added.empty() ? "missed_pulses" : added;
  s.added = added;
  r.steps.push_back(s);
  r.missingEffect = added;
  r.whereFinal.summary = "SUMMARY";
  return r;
}

}  // namespace

TEST(Verdict, AnAddedEffectAtTheNoiseFloorExplainsTheLog) {
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  an::AnalysisResult r = failing("missed_pulses");
  an::wordVerdict(opt, r);
  EXPECT_TRUE(r.explained) << r.verdict;
  EXPECT_EQ(r.verdict.rfind("missing effect: missed_pulses; error 0.5 -> 0.1 nats/sample", 0), 0U) << r.verdict;
  // structure left in LOCATE's breakdowns: not explained, whatever the error
  an::StructureTest t;
  t.breakdown = "wheel phase";
  t.structured = true;
  t.structuredNats = 0.05;
  r.whereFinal.tests.push_back(t);
  an::wordVerdict(opt, r);
  EXPECT_FALSE(r.explained) << r.verdict;
  EXPECT_NE(r.verdict.find("NOT explained: structure remains in what is left, by wheel phase"), std::string::npos)
      << r.verdict;
}

TEST(Verdict, AJitterOfImplausibleSizeIsACaution) {
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  an::AnalysisResult r = failing("sampling_jitter");
  fx::FittedParam p;
  p.key = "sigma_angle";
  p.value = 6.0;  // deg: 0.3 of a pulse spacing of 20 deg
  r.finalParams.push_back({"sampling_jitter", {p}});
  an::wordVerdict(opt, r);
  EXPECT_NE(r.jitterCaution.find("sampling_jitter's sigma of 6 deg is 0.3 of a pulse spacing"), std::string::npos)
      << r.jitterCaution;
  EXPECT_NE(r.verdict.find("; caution: "), std::string::npos) << r.verdict;
  r.finalParams.front().second.front().value = 3.0;  // 0.15 of a spacing: below kImplausibleJitterSpacings
  an::wordVerdict(opt, r);
  EXPECT_TRUE(r.jitterCaution.empty()) << r.jitterCaution;
}

TEST(Verdict, NothingAcceptedSaysWhereTheResidualLives) {
  an::AnalyzeOptions opt;
  opt.diagnose = true;
  an::AnalysisResult r = failing("");
  r.steps.front().candidates.front().contradicted = true;
  an::wordVerdict(opt, r);
  EXPECT_FALSE(r.explained);
  EXPECT_EQ(r.verdict.rfind("no library effect explains the failure: missed_pulses would lower the error", 0), 0U)
      << r.verdict;
  EXPECT_NE(r.verdict.find("Where the residual lives: SUMMARY"), std::string::npos) << r.verdict;
  an::AnalysisResult ok;
  ok.failure = false;
  an::wordVerdict(opt, ok);
  EXPECT_EQ(ok.verdict.rfind("the model (paper) already explains the log", 0), 0U) << ok.verdict;
}

TEST(PhaseTimer, ProgressEstimatesTheTimeLeftFromTheCandidatesDone) {
  an::AnalyzeOptions opt;
  std::vector<an::Progress> seen;
  opt.progress = [&](const an::Progress& p) { seen.push_back(p); };
  an::PhaseTimer timer(opt);
  timer.report("step 1: candidates", "", 0, 4, 0.0);
  timer.report("step 1: candidates", "missed_pulses", 1, 4, 0.0);
  ASSERT_EQ(seen.size(), 2U);
  EXPECT_LT(seen[0].phaseLeftSec, 0.0);  // nothing done yet: unknown
  EXPECT_EQ(seen[1].candidate, "missed_pulses");
  // one of four took the time so far: three more of the same left
  EXPECT_NEAR(seen[1].phaseLeftSec, 3.0 * seen[1].elapsedSec, 1e-9);
  an::AnalyzeOptions quiet;  // no progress callback: nothing is called
  an::PhaseTimer silent(quiet);
  silent.report("fit the model");
  silent.mark("fit the model");
}
