// ISR -> task handoff policies.
//
// Every handoff in the core has exactly one writer (an interrupt) and one reader (the sampling
// task), so no read-modify-write atomic is ever needed: the writer loads its own value and
// stores the next one. What differs between targets is how the reader gets a consistent view:
//
//   AtomicSync                 std::atomic<uint32_t> with release stores / acquire loads, and a
//                              sequence counter for multi-word snapshots (bounded retries).
//                              Requires lock-free 32-bit atomics (static_assert below): x86-64,
//                              AArch64, Cortex-M3/M4/M7, riscv64, armhf.
//   CriticalSectionSync<CS>    plain volatile words, the reader takes CS::Guard (the platform's
//                              interrupt mask) around the read. For cores whose std::atomic is
//                              not lock-free (Cortex-M0/M0+: no LDREX/STREX, no libatomic).
//
// Functions that run in interrupt context are prefixed ISR_ (moteus' convention).
#pragma once

#include <atomic>
#include <cstdint>

#include "rwtacho/core/config.hpp"

// Lock-free 32-bit atomics (int is 32 bits on every target of the core): AtomicSync exists, and
// is the default policy, only where they are. Elsewhere (Cortex-M0/M0+) the platform names its
// CriticalSectionSync<Guard> explicitly.
#if defined(ATOMIC_INT_LOCK_FREE) && ATOMIC_INT_LOCK_FREE == 2
#define RWTACHO_HAVE_LOCK_FREE_ATOMIC32 1
#else
#define RWTACHO_HAVE_LOCK_FREE_ATOMIC32 0
#endif

namespace rwtacho::core {

/// Two words published together by an interrupt (e.g. tick number and counter value).
struct WordPair {
  std::uint32_t a;
  std::uint32_t b;
};

/// Result of a snapshot read: `ok` is false when the writer kept interrupting for
/// cfg::kMaxSnapshotRetries attempts (the value is then the last, possibly torn, read).
struct PairRead {
  WordPair value;
  bool ok;
};

#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32
/// `Atomic` is std::atomic on every target (AtomicSync below). The host preemption model
/// (tests/sync_model) substitutes a cell with the same load/store interface whose every access is
/// a point where its scheduler may run an interrupt, so the real protocol code is what it tests.
template <template <typename> class Atomic = std::atomic>
struct BasicAtomicSync {
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free,
                "AtomicSync needs lock-free 32-bit atomics; use CriticalSectionSync on this target");

  class Word {
   public:
    /// ISR context, single writer: O(1), one relaxed load and one release store.
    void ISR_increment() { v_.store(v_.load(std::memory_order_relaxed) + 1U, std::memory_order_release); }
    void ISR_store(std::uint32_t x) { v_.store(x, std::memory_order_release); }
    /// ISR context, the writer reading back its own value (no other writer exists): relaxed.
    std::uint32_t ISR_loadOwn() const { return v_.load(std::memory_order_relaxed); }
    /// ISR context, another interrupt reading (the tick ISR reading the edge total): acquire,
    /// pairs with the writer's release store.
    std::uint32_t ISR_load() const { return v_.load(std::memory_order_acquire); }
    /// Task context. Pairs with the writer's release store.
    std::uint32_t load() const { return v_.load(std::memory_order_acquire); }

   private:
    Atomic<std::uint32_t> v_{0U};
  };

  /// Sequence-counter snapshot of two words (single writer, never blocks the writer).
  class Pair {
   public:
    /// ISR context. Always inlined: at -Os GCC would otherwise call it out of line from the ISRs
    /// (10 + 16 instructions for ISR_onTick on the Cortex-M4F instead of one straight path).
    [[gnu::always_inline]] void ISR_store(WordPair p) {
      const std::uint32_t s = seq_.load(std::memory_order_relaxed);
      seq_.store(s + 1U, std::memory_order_relaxed);  // odd: write in progress
      std::atomic_thread_fence(std::memory_order_release);
      a_.store(p.a, std::memory_order_relaxed);
      b_.store(p.b, std::memory_order_relaxed);
      seq_.store(s + 2U, std::memory_order_release);  // even: published
    }
    /// Task context. At most cfg::kMaxSnapshotRetries attempts.
    PairRead load() const {
      WordPair p{0U, 0U};
      for (std::uint32_t attempt = 0U; attempt < cfg::kMaxSnapshotRetries; ++attempt) {
        const std::uint32_t s1 = seq_.load(std::memory_order_acquire);
        p.a = a_.load(std::memory_order_relaxed);
        p.b = b_.load(std::memory_order_relaxed);
        std::atomic_thread_fence(std::memory_order_acquire);
        const std::uint32_t s2 = seq_.load(std::memory_order_relaxed);
        if (s1 == s2 && (s1 & 1U) == 0U) {
          return PairRead{p, true};
        }
      }
      return PairRead{p, false};
    }

   private:
    Atomic<std::uint32_t> seq_{0U};
    Atomic<std::uint32_t> a_{0U};
    Atomic<std::uint32_t> b_{0U};
  };
};
using AtomicSync = BasicAtomicSync<>;
#endif  // RWTACHO_HAVE_LOCK_FREE_ATOMIC32

/// CS must provide a default-constructible RAII `CS::Guard` that masks the interrupts that write
/// (platform/<name>/ supplies it; tests use a counting fake). `Cell` is the shared word: volatile
/// on every target; the host preemption model (tests/sync_model) substitutes a stepping cell.
template <typename CS, typename Cell = volatile std::uint32_t>
struct CriticalSectionSync {
  class Word {
   public:
    void ISR_increment() { v_ = v_ + 1U; }
    void ISR_store(std::uint32_t x) { v_ = x; }
    /// ISR context, the writer reading back its own value: no guard (an interrupt handler must
    /// not mask and unmask interrupts on its own account).
    std::uint32_t ISR_loadOwn() const { return v_; }
    /// ISR context, another interrupt reading (the tick ISR reading the edge total): no guard.
    /// One aligned 32-bit word: a single load instruction, atomic on every target of this policy
    /// (every Cortex-M), so the reader sees the value before or after the writer's store, never
    /// half of it. The two-word Pair has no such read: only the task reads it, under the guard.
    std::uint32_t ISR_load() const { return v_; }
    /// Task context: under CS::Guard (an RTOS guard such as taskENTER_CRITICAL may be illegal
    /// in an interrupt, so no ISR_ function calls this).
    std::uint32_t load() const {
      [[maybe_unused]] const typename CS::Guard guard;  // RAII: masks for this scope
      return v_;
    }

   private:
    static_assert(alignof(std::uint32_t) == 4U,
                  "ISR_load relies on one aligned 32-bit word being read by one load instruction");
    Cell v_ = 0U;
  };

  class Pair {
   public:
    void ISR_store(WordPair p) {
      a_ = p.a;
      b_ = p.b;
    }
    PairRead load() const {
      [[maybe_unused]] const typename CS::Guard guard;  // RAII: masks for this scope
      return PairRead{WordPair{a_, b_}, true};
    }

   private:
    Cell a_ = 0U;
    Cell b_ = 0U;
  };
};

}  // namespace rwtacho::core
