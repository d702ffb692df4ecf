// The host preemption model (preemption_model.hpp): the real seqlock (BasicAtomicSync) and
// critical-section (CriticalSectionSync) code, and the core's TickLatch and PulseCounter built on
// them, read under every schedule of one task read against 1..N interrupt writes. A read that
// reports itself consistent must return a value that was published at some instant during the
// read (linearisable: never torn, never older than the read's start); a read that gives up must
// have been hit by at least kMaxSnapshotRetries writes. Two deliberately broken protocols prove
// that the enumerator finds torn reads where they exist.
#include <cstdint>
#include <functional>
#include <gtest/gtest.h>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "preemption_model.hpp"
#include "rwtacho/core/config.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/sync.hpp"

namespace {

using rwtacho::core::PairRead;
using rwtacho::core::WordPair;
using rwtacho::core::cfg::kMaxSnapshotRetries;
using namespace rwtacho::sync_model;

using StepSync = rwtacho::core::BasicAtomicSync<StepAtomic>;
using StepCsSync = rwtacho::core::CriticalSectionSync<ModelCs, StepCell>;
using BrokenCsSync = rwtacho::core::CriticalSectionSync<NoMaskCs, StepCell>;

constexpr std::uint32_t kSeed = 20261214U;
// More points than the longest read has (kMaxSnapshotRetries attempts of 4 accesses, a guard):
// the positions past the read's end are the "write after the read" cases.
constexpr std::size_t kMaxPoint = 4U * kMaxSnapshotRetries + 3U;

struct Tally {
  std::size_t schedules = 0;
  std::size_t consistentReads = 0;
  std::size_t gaveUp = 0;
  std::size_t torn = 0;   ///< reported consistent, but not a value that was ever published
  std::size_t stale = 0;  ///< a published value, but one replaced before the read began
  std::size_t maxPointsInRead = 0;
};

/// A protocol under test: reset() builds a fresh object, write(v) is the ISR (it returns the
/// value it published, derived from the seeded v), read() the task.
struct Protocol {
  std::function<void()> reset;
  std::function<WordPair(const WordPair&)> write;
  std::function<PairRead()> read;
  WordPair initial;  ///< what read() returns before any write
};

/// The values the writes publish: seeded, pairwise distinct in both words, so that any mix of
/// two of them (a torn read) is not itself one of them.
std::vector<WordPair> seededWrites(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<WordPair> v;
  while (v.size() < n) {
    const WordPair p{static_cast<std::uint32_t>(rng()), static_cast<std::uint32_t>(rng())};
    bool distinct = p.a != 0U && p.b != 0U;
    for (const WordPair& q : v) {
      distinct = distinct && q.a != p.a && q.b != p.b;
    }
    if (distinct) {
      v.push_back(p);
    }
  }
  return v;
}

bool operator==(const WordPair& x, const WordPair& y) { return x.a == y.a && x.b == y.b; }

/// Every non-decreasing placement of `nWrites` writes on the points 0..kMaxPoint of one read.
Tally explore(const Protocol& proto, std::size_t nWrites, std::uint32_t seed) {
  Tally tally;
  const std::vector<WordPair> values = seededWrites(nWrites, seed);
  std::vector<std::size_t> at(nWrites, 0U);
  for (;;) {
    proto.reset();
    // history[j]: the published value after j writes
    std::vector<WordPair> history{proto.initial};
    Scheduler sched(at, [&](std::size_t k) { history.push_back(proto.write(values[k])); });
    Scheduler::current() = &sched;
    // writes due before the first access happen before the read: the read must not return
    // anything older than the last of them
    std::size_t before = 0;
    while (before < nWrites && at[before] == 0U) {
      ++before;
    }
    const PairRead r = proto.read();
    const std::size_t after = sched.fired();
    tally.maxPointsInRead = std::max(tally.maxPointsInRead, sched.points());
    const std::size_t during = sched.firedDuringRead();
    sched.finish();
    Scheduler::current() = nullptr;
    ++tally.schedules;
    if (!r.ok) {
      ++tally.gaveUp;
      EXPECT_GE(during, kMaxSnapshotRetries) << "gave up after only " << during << " overlapping writes";
    } else {
      ++tally.consistentReads;
      bool published = false;
      bool current = false;
      for (std::size_t j = 0; j < history.size(); ++j) {
        if (history[j] == r.value) {
          published = true;
          current = current || (j >= before && j <= after);
        }
      }
      tally.torn += published ? 0U : 1U;
      tally.stale += (published && !current) ? 1U : 0U;
    }
    // next placement (odometer over non-decreasing sequences)
    std::size_t k = nWrites;
    while (k > 0 && at[k - 1] == kMaxPoint) {
      --k;
    }
    if (k == 0) {
      break;
    }
    ++at[k - 1];
    for (std::size_t j = k; j < nWrites; ++j) {
      at[j] = at[k - 1];
    }
  }
  return tally;
}

void report(const std::string& what, std::size_t nWrites, const Tally& t) {
  std::cout << "[sync_model] " << what << ", 1 read vs " << nWrites << " write(s): " << t.schedules << " schedules, "
            << t.consistentReads << " consistent, " << t.gaveUp << " gave up, " << t.torn << " torn, " << t.stale
            << " stale, up to " << t.maxPointsInRead << " preemption points per read\n";
  ::testing::Test::RecordProperty(what + "_" + std::to_string(nWrites) + "_schedules", static_cast<int>(t.schedules));
}

/// Every schedule of 1..maxWrites writes; no torn or stale read; gives up only when forced.
void expectLinearisable(const std::string& what, const Protocol& proto, std::size_t maxWrites) {
  for (std::size_t n = 1; n <= maxWrites; ++n) {
    const Tally t = explore(proto, n, kSeed + static_cast<std::uint32_t>(n));
    report(what, n, t);
    EXPECT_EQ(0U, t.torn) << what << ": torn reads with " << n << " writes";
    EXPECT_EQ(0U, t.stale) << what << ": stale reads with " << n << " writes";
    EXPECT_GT(t.schedules, kMaxPoint) << "the enumerator did not run";
    if (n < kMaxSnapshotRetries) {
      EXPECT_EQ(0U, t.gaveUp) << what << ": gave up with fewer writes than retries";
    }
  }
}

template <typename Sync>
Protocol pairProtocol(std::unique_ptr<typename Sync::Pair>& p) {
  return Protocol{[&p] { p = std::make_unique<typename Sync::Pair>(); },
                  [&p](const WordPair& v) {
                    p->ISR_store(v);
                    return v;
                  },
                  [&p] { return p->load(); }, WordPair{0U, 0U}};
}

}  // namespace

TEST(SeqlockModel, PairIsLinearisableUnderEveryPreemptionOfOneReadByOneToFiveWrites) {
  std::unique_ptr<StepSync::Pair> p;
  expectLinearisable("seqlock Pair", pairProtocol<StepSync>(p), kMaxSnapshotRetries + 1U);
}

TEST(SeqlockModel, ReadGivesUpFlaggedWhenEveryAttemptIsHit) {
  // one write inside each attempt: the read must say so (ok = false), never pass a torn value
  std::unique_ptr<StepSync::Pair> p;
  const Tally t = explore(pairProtocol<StepSync>(p), kMaxSnapshotRetries, kSeed);
  EXPECT_GT(t.gaveUp, 0U) << "no schedule exhausted the retries: the model misses the give-up path";
  EXPECT_EQ(0U, t.torn);
}

TEST(CriticalSectionModel, PairIsLinearisableUnderEveryPreemptionOfOneReadByOneToFiveWrites) {
  std::unique_ptr<StepCsSync::Pair> p;
  expectLinearisable("critical-section Pair", pairProtocol<StepCsSync>(p), kMaxSnapshotRetries + 1U);
}

TEST(CriticalSectionModel, WithoutTheMaskTheModelFindsTornReads) {
  std::unique_ptr<BrokenCsSync::Pair> p;
  const Tally t = explore(pairProtocol<BrokenCsSync>(p), 1U, kSeed);
  report("unmasked critical section (broken on purpose)", 1U, t);
  EXPECT_GT(t.torn, 0U) << "the model did not catch a read that is not protected at all";
}

namespace {
/// A seqlock that checks the sequence only once, before reading: broken on purpose.
struct SingleCheckPair {
  void ISR_store(WordPair p) {
    seq_.store(seq_.load() + 1U);
    a_.store(p.a);
    b_.store(p.b);
    seq_.store(seq_.load() + 1U);
  }
  PairRead load() const {
    const std::uint32_t s = seq_.load();
    const WordPair p{a_.load(), b_.load()};
    return PairRead{p, (s & 1U) == 0U};
  }
  StepAtomic<std::uint32_t> seq_{0U};
  StepAtomic<std::uint32_t> a_{0U};
  StepAtomic<std::uint32_t> b_{0U};
};
struct SingleCheckSync {
  using Pair = SingleCheckPair;
};
}  // namespace

TEST(SeqlockModel, ASeqlockWithoutTheSecondCheckIsCaughtTorn) {
  std::unique_ptr<SingleCheckPair> p;
  const Tally t = explore(pairProtocol<SingleCheckSync>(p), 1U, kSeed);
  report("single-check seqlock (broken on purpose)", 1U, t);
  EXPECT_GT(t.torn, 0U);
}

namespace {
/// The core's tick latch (tick number, counter value) on a policy: tick k publishes (k, b_k).
template <typename Sync>
Protocol tickLatchProtocol(std::unique_ptr<rwtacho::core::TickLatch<Sync>>& l, std::uint32_t& ticks) {
  return Protocol{[&l, &ticks] {
                    l = std::make_unique<rwtacho::core::TickLatch<Sync>>();
                    ticks = 0U;
                  },
                  [&l, &ticks](const WordPair& v) {
                    l->ISR_onTick(v.b);
                    return WordPair{++ticks, v.b};
                  },
                  [&l] {
                    const rwtacho::core::TickSample s = l->read();
                    return PairRead{WordPair{s.tickSeq, s.counterRaw}, s.consistent};
                  },
                  WordPair{0U, 0U}};
}

/// The pulse counter's capture snapshot: edge k publishes (total after k edges, capture time b_k).
template <typename Sync>
Protocol captureProtocol(std::unique_ptr<rwtacho::core::PulseCounter<Sync>>& c, std::uint32_t& edges) {
  return Protocol{[&c, &edges] {
                    c = std::make_unique<rwtacho::core::PulseCounter<Sync>>();
                    edges = 0U;
                  },
                  [&c, &edges](const WordPair& v) {
                    c->ISR_onEdgeCaptured(v.b);
                    return WordPair{++edges, v.b};
                  },
                  [&c] { return c->lastCapture(); }, WordPair{0U, 0U}};
}
}  // namespace

TEST(SeqlockModel, TickLatchIsLinearisableUnderEveryPreemption) {
  std::unique_ptr<rwtacho::core::TickLatch<StepSync>> l;
  std::uint32_t ticks = 0U;
  expectLinearisable("seqlock TickLatch", tickLatchProtocol<StepSync>(l, ticks), kMaxSnapshotRetries + 1U);
}

TEST(CriticalSectionModel, TickLatchIsLinearisableUnderEveryPreemption) {
  std::unique_ptr<rwtacho::core::TickLatch<StepCsSync>> l;
  std::uint32_t ticks = 0U;
  expectLinearisable("critical-section TickLatch", tickLatchProtocol<StepCsSync>(l, ticks), kMaxSnapshotRetries + 1U);
}

TEST(SeqlockModel, PulseCounterCaptureIsLinearisableUnderEveryPreemption) {
  std::unique_ptr<rwtacho::core::PulseCounter<StepSync>> c;
  std::uint32_t edges = 0U;
  expectLinearisable("seqlock PulseCounter capture", captureProtocol<StepSync>(c, edges), kMaxSnapshotRetries + 1U);
}

TEST(CriticalSectionModel, PulseCounterCaptureIsLinearisableUnderEveryPreemption) {
  std::unique_ptr<rwtacho::core::PulseCounter<StepCsSync>> c;
  std::uint32_t edges = 0U;
  expectLinearisable("critical-section PulseCounter capture", captureProtocol<StepCsSync>(c, edges),
                     kMaxSnapshotRetries + 1U);
}

/// The edge total is one word: a read between increments returns the total before or after
/// each of them, never anything else, on both policies.
template <typename Sync>
void expectTotalBetweenBeforeAndAfter() {
  for (std::size_t edgesInRead = 0; edgesInRead <= 3U; ++edgesInRead) {
    for (std::size_t pos = 0; pos <= 3U; ++pos) {
      rwtacho::core::PulseCounter<Sync> c;
      std::vector<std::size_t> at(edgesInRead, pos);
      Scheduler sched(at, [&](std::size_t) { c.ISR_onEdge(); });
      Scheduler::current() = &sched;
      const std::uint32_t before = pos == 0U ? static_cast<std::uint32_t>(edgesInRead) : 0U;
      const std::uint32_t v = c.total();
      const std::size_t fired = sched.fired();
      sched.finish();
      Scheduler::current() = nullptr;
      EXPECT_GE(v, before);
      EXPECT_LE(v, fired);
      EXPECT_EQ(edgesInRead, c.total());
    }
  }
}

TEST(SeqlockModel, EdgeTotalIsNeverTorn) { expectTotalBetweenBeforeAndAfter<StepSync>(); }
TEST(CriticalSectionModel, EdgeTotalIsNeverTorn) { expectTotalBetweenBeforeAndAfter<StepCsSync>(); }
