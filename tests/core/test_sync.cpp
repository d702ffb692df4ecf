// ISR -> task handoff policies (include/rwtacho/core/sync.hpp): AtomicSync and
// CriticalSectionSync<CS>, the latter with the counting fake CS of tests/fakes.
#include <CppUTest/TestHarness.h>
#include <cstdint>

#include "fakes/counting_critical_section.hpp"
#include "rwtacho/core/sync.hpp"

#if defined(__linux__) || defined(__APPLE__)
#define RWTACHO_TEST_HAVE_THREADS 1
#include <CppUTest/MemoryLeakWarningPlugin.h>
#include <atomic>
#include <thread>
#endif

#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32
using rwtacho::core::AtomicSync;
#endif
using rwtacho::core::CriticalSectionSync;
using rwtacho::core::PairRead;
using rwtacho::core::WordPair;
using rwtacho::fakes::CountingCriticalSection;
using rwtacho::fakes::IsrScope;
using CsSync = CriticalSectionSync<CountingCriticalSection>;

namespace {
template <typename Word>
void expectWordBehaviour() {
  Word w;
  UNSIGNED_LONGS_EQUAL(0U, w.load());
  w.ISR_increment();
  w.ISR_increment();
  UNSIGNED_LONGS_EQUAL(2U, w.load());
  UNSIGNED_LONGS_EQUAL(2U, w.ISR_loadOwn());
  UNSIGNED_LONGS_EQUAL(2U, w.ISR_load());
  w.ISR_store(0xFFFFFFFFU);
  w.ISR_increment();  // unsigned: wraps to 0, no UB
  UNSIGNED_LONGS_EQUAL(0U, w.load());
}
template <typename Pair>
void expectPairBehaviour() {
  Pair p;
  PairRead r = p.load();
  CHECK_TRUE(r.ok);
  UNSIGNED_LONGS_EQUAL(0U, r.value.a);
  UNSIGNED_LONGS_EQUAL(0U, r.value.b);
  for (std::uint32_t i = 1U; i < 50U; ++i) {
    p.ISR_store(WordPair{i, ~i});
    r = p.load();
    CHECK_TRUE(r.ok);
    UNSIGNED_LONGS_EQUAL(i, r.value.a);
    UNSIGNED_LONGS_EQUAL(~i, r.value.b);
  }
}
}  // namespace

#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32  // not on a Cortex-M0: sync.hpp leaves AtomicSync out
TEST_GROUP(AtomicSync){};

TEST(AtomicSync, WordIncrementsLoadsAndWraps) { expectWordBehaviour<AtomicSync::Word>(); }

TEST(AtomicSync, PairPublishesBothWordsTogether) { expectPairBehaviour<AtomicSync::Pair>(); }

TEST(AtomicSync, Is32BitLockFreeOnThisTarget) {
  // The static_assert in sync.hpp proves it at compile time; this documents it in the test log.
  CHECK_TRUE(std::atomic<std::uint32_t>::is_always_lock_free);
}

#if defined(RWTACHO_TEST_HAVE_THREADS)
// A real concurrent writer (a thread standing in for the ISR): every read the seqlock reports as
// consistent must be a pair the writer actually published (b == a * K), never half of one.
TEST(AtomicSync, PairNeverReturnsATornReadAsConsistent) {
  constexpr std::uint32_t kMul = 2654435761U;
  constexpr std::uint32_t kReads = 3'000'000U;
  AtomicSync::Pair pair;
  std::atomic<bool> go{false};
  std::atomic<bool> stop{false};
  std::uint32_t okReads = 0U;
  std::uint32_t bad = 0U;
  std::uint32_t written = 0U;
  MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();  // std::thread allocates its state
  {
    // the writer publishes (i, i*K) until the reader is done, so the two always overlap
    std::thread writer([&pair, &go, &stop, &written] {
      while (!go.load(std::memory_order_acquire)) {
      }
      std::uint32_t i = 0U;
      while (!stop.load(std::memory_order_relaxed)) {
        ++i;
        pair.ISR_store(WordPair{i, i * kMul});
      }
      written = i;
    });
    go.store(true, std::memory_order_release);
    for (std::uint32_t n = 0U; n < kReads; ++n) {
      const PairRead r = pair.load();
      if (r.ok) {
        ++okReads;
        bad += (r.value.b != r.value.a * kMul) ? 1U : 0U;
      }  // else: torn on every retry; reported as such, never returned as consistent
    }
    stop.store(true, std::memory_order_relaxed);
    writer.join();
  }
  MemoryLeakWarningPlugin::restoreNewDeleteOverloads();
  UNSIGNED_LONGS_EQUAL(0U, bad);
  CHECK_TRUE(okReads > 0U);
  const PairRead last = pair.load();
  CHECK_TRUE(last.ok);
  UNSIGNED_LONGS_EQUAL(written, last.value.a);
}
#endif

#endif  // RWTACHO_HAVE_LOCK_FREE_ATOMIC32

TEST_GROUP(CriticalSectionSync){void setup() override{CountingCriticalSection::reset();
}
}
;

TEST(CriticalSectionSync, WordIncrementsLoadsAndWraps) { expectWordBehaviour<CsSync::Word>(); }

TEST(CriticalSectionSync, PairPublishesBothWordsTogether) { expectPairBehaviour<CsSync::Pair>(); }

TEST(CriticalSectionSync, EveryTaskReadTakesTheGuardExactlyOnce) {
  CsSync::Word w;
  CsSync::Pair p;
  (void)w.load();
  UNSIGNED_LONGS_EQUAL(1U, CountingCriticalSection::entered);
  (void)p.load();
  UNSIGNED_LONGS_EQUAL(2U, CountingCriticalSection::entered);
  UNSIGNED_LONGS_EQUAL(2U, CountingCriticalSection::exited);
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::depth);
  UNSIGNED_LONGS_EQUAL(1U, CountingCriticalSection::maxDepth);  // never nested
}

TEST(CriticalSectionSync, IsrWritesNeverTakeTheGuard) {
  CsSync::Word w;
  CsSync::Pair p;
  {
    const IsrScope isr;
    w.ISR_increment();
    w.ISR_store(5U);
    (void)w.ISR_loadOwn();
    (void)w.ISR_load();
    p.ISR_store(WordPair{1U, 2U});
  }
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::entered);
  UNSIGNED_LONGS_EQUAL(0U, CountingCriticalSection::takenInIsr);
}
