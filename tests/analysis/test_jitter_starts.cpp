// The jitter fit's two starts (fitJitterSigma, src/effects/term_common.hpp): from the current
// structure and from a restarted one. Issue 13: on the 1 000 000-sample sampling-jitter log the
// edge-jitter refit on the whole log took 57.7 s of the run's 75.8 s with its two starts one after
// the other on one thread, while the other thread idled after the sampling-jitter refit ended.
// The cold start now runs on a fork of the engine (Engine::forkForRestart), beside the warm start
// when a fit thread is free (fit_threads.hpp); the result must be the serial order's, bit for bit.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "engine_impl.hpp"
#include "fit_threads.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "test_data_log.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;

namespace {

using an::testing::readDataLog;

/// The sampling-jitter log (P 18, 1500 rpm), its first `n` samples, with or without ref_rpm.
an::Observations jitterLog(std::size_t n, bool withRef) {
  an::Observations o = readDataLog("jitter_P18_1500rpm_3000.csv").slice(0, n);
  if (!withRef) {
    o.refRpm.clear();
  }
  return o;
}

/// A freezing latch with ref_rpm: P 36 at 1003 rpm (601.8 pulses/s, 60 or 61 a sample), frozen
/// at sample 40 and every 50 samples after it, n samples.
an::Observations latchLog(std::size_t n) {
  an::Observations o;
  o.pulsesPerRev = 36;
  o.tsSec = 0.1;
  const double rpm = 1003.0;
  std::int64_t before = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.1 * static_cast<double>(i + 1);
    const auto passed = static_cast<std::int64_t>(std::floor(0.37 + rpm / 60.0 * 36.0 * t));
    o.t.push_back(t);
    o.counts.push_back(passed - before);
    o.refRpm.push_back(rpm);
    before = passed;
  }
  for (std::size_t f = 40; f + 1 < n; f += 50) {
    o.counts[f + 1] += o.counts[f];
    o.counts[f] = 0;
  }
  return o;
}

std::unique_ptr<an::Engine> engineWith(const an::Observations& o, const std::vector<std::string>& effects) {
  auto e = std::make_unique<an::Engine>(o);
  std::vector<std::unique_ptr<fx::ModelTerm>> terms;
  for (const std::string& name : effects) {
    terms.push_back(an::makeTerm(name));
    EXPECT_NE(terms.back(), nullptr) << name;
  }
  e->setTerms(std::move(terms));
  return e;
}

struct Fitted {
  std::vector<fx::FittedParam> params;  // every term's, in order
  double logLik = 0.0;
  an::Evaluation eval;
  std::vector<double> u, offsets;
};

Fitted fitModel(const an::Observations& o, const std::vector<std::string>& effects, unsigned threads) {
  Fitted out;
  auto e = engineWith(o, effects);
  // one job on `threads` fit threads: with two, the other thread is free for the cold start
  an::runJobs(
      1, threads, [&](std::size_t) { e->fitAll(); }, [](std::size_t, double) {});
  for (const auto& t : e->terms()) {
    const auto p = t->fitted(*e);
    out.params.insert(out.params.end(), p.begin(), p.end());
  }
  out.logLik = e->logLikelihood();
  out.eval = e->evaluate(true);
  out.u = e->trajectory();
  out.offsets = e->offsets();
  return out;
}

void expectSame(const Fitted& a, const Fitted& b) {
  ASSERT_EQ(a.params.size(), b.params.size());
  for (std::size_t i = 0; i < a.params.size(); ++i) {
    EXPECT_EQ(a.params[i].key, b.params[i].key);
    EXPECT_EQ(a.params[i].value, b.params[i].value) << a.params[i].key;
    EXPECT_EQ(a.params[i].uncertainty, b.params[i].uncertainty) << a.params[i].key;
  }
  EXPECT_EQ(a.logLik, b.logLik);
  EXPECT_EQ(a.eval.meanNll, b.eval.meanNll);
  EXPECT_EQ(a.eval.noiseFloor, b.eval.noiseFloor);
  EXPECT_EQ(a.eval.nll, b.eval.nll);
  EXPECT_EQ(a.eval.truePulses, b.eval.truePulses);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.offsets, b.offsets);
}

// On a job of two threads (a second free for runBeside), the first term's (the latch's) own fit
// offers two structure refits' halves plus three: its scalar fit's passes two at a time
void expectTheLatchsFitOffersThreeHalvesMore(an::Engine& e) {
  std::size_t refitOffers = 0;
  std::size_t fitOffers = 0;
  an::runJobs(
      1, 2,
      [&](std::size_t) {
        e.fitAll();
        const std::size_t r0 = an::halvesOffered();
        e.refitStructure();
        refitOffers = an::halvesOffered() - r0;
        const std::size_t f0 = an::halvesOffered();
        e.terms()[0]->fit(e);
        fitOffers = an::halvesOffered() - f0;
      },
      [](std::size_t, double) {});
  EXPECT_EQ(fitOffers, 2 * refitOffers + 3)
      << "the latch's fit offered " << fitOffers << " halves, a structure refit " << refitOffers;
}

}  // namespace

// Analyze.*: these also run under ThreadSanitizer (the host-tsan preset's filter).
TEST(Analyze, RunBesideRunsTheSecondHalfOnAFreeFitThread) {
  // `here` waits (up to 20 s) for `beside` to start: only true when they run at the same time
  std::atomic<bool> besideStarted{false};
  bool together = false;
  std::thread::id hereThread, besideThread;
  const std::size_t before = an::halvesRunElsewhere();
  an::runJobs(
      1, 2,
      [&](std::size_t) {
        EXPECT_TRUE(an::besideCanRunElsewhere());
        an::runBeside(
            [&] {
              hereThread = std::this_thread::get_id();
              const auto t0 = std::chrono::steady_clock::now();
              while (!besideStarted.load() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
              }
              together = besideStarted.load();
            },
            [&] {
              besideThread = std::this_thread::get_id();
              besideStarted.store(true);
            });
      },
      [](std::size_t, double) {});
  EXPECT_TRUE(together) << "the second half did not start while the first ran";
  EXPECT_NE(hereThread, besideThread);
  EXPECT_EQ(an::halvesRunElsewhere(), before + 1);
}

TEST(Analyze, RunBesideOnOneThreadOrOutsideTheFitThreadsRunsInOrder) {
  std::vector<int> order;
  EXPECT_FALSE(an::besideCanRunElsewhere());
  an::runBeside([&] { order.push_back(1); }, [&] { order.push_back(2); });
  an::runJobs(
      1, 1,
      [&](std::size_t) {
        EXPECT_FALSE(an::besideCanRunElsewhere());
        an::runBeside([&] { order.push_back(3); }, [&] { order.push_back(4); });
      },
      [](std::size_t, double) {});
  EXPECT_EQ(order, (std::vector<int>{1, 2, 3, 4}));
}

TEST(Analyze, EveryJobRunsOnceAndEveryHalfBeforeItsJobEnds) {
  // more jobs than threads, each handing a half over: every half ran, before its job's done()
  constexpr std::size_t kJobs = 7;
  std::vector<std::atomic<int>> ran(kJobs), halves(kJobs), halvesAtDone(kJobs);
  an::runJobs(
      kJobs, 2,
      [&](std::size_t k) {
        ran[k].fetch_add(1);
        an::runBeside([] { std::this_thread::sleep_for(std::chrono::milliseconds(2)); },
                      [&halves, k] { halves[k].fetch_add(1); });
      },
      [&](std::size_t k, double sec) {
        EXPECT_GE(sec, 0.0);
        halvesAtDone[k].store(halves[k].load());
      });
  for (std::size_t k = 0; k < kJobs; ++k) {
    EXPECT_EQ(ran[k].load(), 1) << k;
    EXPECT_EQ(halvesAtDone[k].load(), 1) << k;
  }
}

TEST(JitterStarts, AForkForARestartOnlyInsideTheFitThreadsAndWhenTheRestartReadsNothing) {
  const an::Observations withRef = jitterLog(600, true);
  auto jitter = engineWith(withRef, {"edge_jitter"});
  fx::ModelTerm* copy = nullptr;
  // outside the fit threads: no thread to run it
  EXPECT_EQ(jitter->forkForRestart(*jitter->terms()[0], copy), nullptr);
  EXPECT_TRUE(jitter->restartReadsNothing());
  // a trajectory basis: the restarted fit starts from its coefficients, which the first start moves
  auto drift = engineWith(withRef, {"clock_drift", "edge_jitter"});
  EXPECT_FALSE(drift->restartReadsNothing());
  // without a reference: the progressive start lays a new trajectory; a short log's path does not
  EXPECT_TRUE(engineWith(jitterLog(600, false), {"edge_jitter"})->restartReadsNothing());
  EXPECT_FALSE(engineWith(jitterLog(400, false), {"edge_jitter"})->restartReadsNothing());
  an::runJobs(
      1, 2,
      [&](std::size_t) {
        std::unique_ptr<fx::FitContext> fork = jitter->forkForRestart(*jitter->terms()[0], copy);
        ASSERT_NE(fork, nullptr);
        ASSERT_NE(copy, nullptr);
        EXPECT_NE(copy, jitter->terms()[0].get());
        EXPECT_EQ(&copy->effect(), &jitter->terms()[0]->effect());
        EXPECT_EQ(fork->samples(), jitter->samples());
        EXPECT_EQ(drift->forkForRestart(*drift->terms()[1], copy), nullptr);
        EXPECT_EQ(copy, nullptr);
        // a term the engine does not hold
        const auto stranger = an::makeTerm("edge_jitter");
        EXPECT_EQ(jitter->forkForRestart(*stranger, copy), nullptr);
      },
      [](std::size_t, double) {});
}

TEST(Analyze, TheJitterStartsSideBySideGiveTheSerialResultWithRef) {
  // the edge jitter from the reference's phase scan: both starts, the same choice, sigma, structure
  const an::Observations o = jitterLog(700, true);
  const std::size_t before = an::halvesRunElsewhere();
  const Fitted two = fitModel(o, {"edge_jitter"}, 2);
  EXPECT_GT(an::halvesRunElsewhere(), before) << "the cold start did not run on the free thread";
  const Fitted one = fitModel(o, {"edge_jitter"}, 1);
  expectSame(one, two);
}

TEST(Analyze, TheJitterStartsSideBySideGiveTheSerialResultWithoutRef) {
  // sampling jitter from the progressive start (no reference), with missed pulses beside it
  const an::Observations o = jitterLog(700, false);
  const Fitted two = fitModel(o, {"sampling_jitter"}, 2);
  const Fitted one = fitModel(o, {"sampling_jitter"}, 1);
  expectSame(one, two);
}

TEST(JitterStarts, WithATrajectoryBasisTheStartsRunInOrder) {
  // clock drift beside the jitter: no fork (the restart reads the drift's coefficients), no half
  // handed over, and the same result as on one thread
  const an::Observations o = jitterLog(600, true);
  const std::size_t before = an::halvesRunElsewhere();
  const std::size_t scansBefore = an::referenceScanHalvesElsewhere();
  const Fitted two = fitModel(o, {"clock_drift", "sampling_jitter"}, 2);
  // the only halves handed over are the phase scans' (below), none a jitter's cold start
  EXPECT_EQ(an::halvesRunElsewhere() - before, an::referenceScanHalvesElsewhere() - scansBefore);
  const Fitted one = fitModel(o, {"clock_drift", "sampling_jitter"}, 1);
  expectSame(one, two);
}

TEST(Analyze, AColdStartThatWinsIsTakenOverFromTheFork) {
  // the missed-pulse log (P 30, 3000 rpm: 150 pulses a sample, a whole number) fitted with an edge
  // jitter alone: the start from the restarted structure wins here (by 26 nats), so the structure
  // comes back from the fork (Engine::adoptStructure)
  const an::Observations o = readDataLog("missed_P30_3000rpm_2000.csv");
  const Fitted two = fitModel(o, {"edge_jitter"}, 2);
  const Fitted one = fitModel(o, {"edge_jitter"}, 1);
  expectSame(one, two);
}

// Issue 13: under an accepted wide edge jitter, clock drift's ten starts each scan the reference's
// phase (64 forward passes with the jitter's emission) one after the other; that was the longest
// job of the 20 000-sample jitter case's step 2. The scan's passes now run two at a time, the
// second on a free fit thread; the result must be the one thread's, bit for bit. On main no half
// is handed over here (clock drift is a trajectory basis: no fork), so the first check fails.
TEST(Analyze, TheReferencePhaseScanTwoPassesAtATimeGivesTheSerialResult) {
  const an::Observations o = jitterLog(600, true);
  const std::size_t before = an::halvesRunElsewhere();
  const std::size_t scansBefore = an::referenceScanHalvesElsewhere();
  const Fitted two = fitModel(o, {"clock_drift", "edge_jitter"}, 2);
  EXPECT_GT(an::halvesRunElsewhere(), before) << "no phase scan ran a pass on the free thread";
  EXPECT_GT(an::referenceScanHalvesElsewhere(), scansBefore);
  const Fitted one = fitModel(o, {"clock_drift", "edge_jitter"}, 1);
  expectSame(one, two);
}

// Issue 13: on the 20 000-sample freezing_latch_P36_6000rpm.csv the latch's refit on the whole log
// ran its scalar fit (fitScalarLog: 8 grid points, 12 golden steps, 2 for the curvature, each a
// forward pass of the whole log) one pass after another. The passes that wait for none of the
// others (the grid's, the golden search's first two, the curvature's two) now go in pairs, the
// second on a fork, offered to a free fit thread (fitScalarLogBeside): three halves offered per fit
// besides what its two structure refits offer (main 13651da: none; counted as offered, not as run
// elsewhere, which depends on the scheduling). The result must be the one thread's, bit for bit.
TEST(Analyze, TheLatchsScalarFitTwoPassesAtATimeGivesTheSerialResult) {
  const an::Observations o = latchLog(600);
  auto e = engineWith(o, {"freezing_latch"});
  expectTheLatchsFitOffersThreeHalvesMore(*e);
  const Fitted two = fitModel(o, {"freezing_latch"}, 2);
  const Fitted one = fitModel(o, {"freezing_latch"}, 1);
  expectSame(one, two);
  ASSERT_FALSE(one.params.empty());
  EXPECT_GT(one.params[0].value, 0.005);  // the latch is found: 11 freezes in 600 samples
  EXPECT_LT(one.params[0].value, 0.05);
}

// Issue 13: in step 2 of the 20 000-sample freezing_latch_P36_6000rpm.csv, the candidates with a
// trajectory basis beside the latch (speed_ripple, clock_drift, acceleration, nonuniformity) ran
// the latch's scalar-fit passes one after another: forkForRestart() refuses a fork when a restart
// reads the basis's coefficients (restartReadsNothing()), which the passes, each at a fixed
// structure, do not need. They take a fork for evaluation (forkForEvaluation()), so the latch's fit
// beside speed_ripple offers its three halves too (main: none), with the one thread's result, bit for bit.
TEST(Analyze, TheLatchsScalarFitBesideATrajectoryBasisTwoPassesAtATimeGivesTheSerialResult) {
  const an::Observations o = latchLog(600);
  auto e = engineWith(o, {"freezing_latch", "speed_ripple"});
  EXPECT_FALSE(e->restartReadsNothing());
  expectTheLatchsFitOffersThreeHalvesMore(*e);
  const Fitted two = fitModel(o, {"freezing_latch", "speed_ripple"}, 2);
  const Fitted one = fitModel(o, {"freezing_latch", "speed_ripple"}, 1);
  expectSame(one, two);
}
