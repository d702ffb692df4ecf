// Every tacho edge's capture timestamp, from the edge interrupt to the sampling task: a
// single-producer single-consumer ring (ETL queue_spsc_atomic). Today's PulseCounter keeps only
// the last captured edge; the T-method, M/T-method, the calibrated estimator and the pulse-health
// check need all of them.
//
//   tacho edge --ISR--> PulseCounter::ISR_onEdgeCaptured(t); EdgeRing::ISR_push(total, t)
//   sampling task -----> EdgeRing::pop() until the edge sequence reaches the tick's count
//
// Each entry carries the edge's sequence number (the wrapping edge total after it) so that the
// task takes exactly the edges of its sample (the ISR may already have queued later ones) and
// sees dropped edges as a gap in the sequence. A full ring drops the new edge (never blocks,
// never overwrites an entry the task may be reading) and counts it.
//
// Ordering: the ISR writes the entry, then publishes head with a release store; the task loads
// head with acquire, reads entries, then publishes tail with release; the ISR loads tail with
// acquire before reusing a slot. Without lock-free atomics (Cortex-M0) the indices are volatile
// words: there the ISR and the task share one core, an aligned 32-bit load or store is one
// instruction, and the task never writes what the ISR writes.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "rwtacho/core/calibration_config.hpp"
#include "rwtacho/core/sync.hpp"

namespace rwtacho::core {

struct CapturedEdge {
  std::uint32_t seq;           ///< wrapping edge total after this edge (PulseCounter::total())
  std::uint32_t captureTicks;  ///< capture-timer value latched by hardware at the edge
};

namespace detail {
#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32
class RingIndex {
 public:
  void store(std::uint32_t v) { v_.store(v, std::memory_order_release); }
  std::uint32_t load() const { return v_.load(std::memory_order_acquire); }
  std::uint32_t loadOwn() const { return v_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint32_t> v_{0U};
};
#else
class RingIndex {
 public:
  void store(std::uint32_t v) { v_ = v; }
  std::uint32_t load() const { return v_; }
  std::uint32_t loadOwn() const { return v_; }

 private:
  volatile std::uint32_t v_ = 0U;
};
#endif
}  // namespace detail

template <std::uint32_t Capacity = calcfg::kEdgeRingCapacity>
class EdgeRing {
  static_assert(Capacity >= 2U && (Capacity & (Capacity - 1U)) == 0U, "capacity must be a power of two");

 public:
  /// ISR context (tacho edge). O(1): one entry write and one release store, or a drop count.
  void ISR_push(std::uint32_t seq, std::uint32_t captureTicks) {
    const std::uint32_t head = head_.loadOwn();
    if (head - tail_.load() >= Capacity) {  // wrapping difference: entries in the ring
      dropped_.store(dropped_.loadOwn() + 1U);
      return;
    }
    slots_[head & (Capacity - 1U)] = CapturedEdge{seq, captureTicks};
    head_.store(head + 1U);
  }

  /// Task context. The oldest entry, without removing it; false when the ring is empty.
  bool peek(CapturedEdge& out) const {
    const std::uint32_t tail = tail_.loadOwn();
    if (head_.load() == tail) {
      return false;
    }
    out = slots_[tail & (Capacity - 1U)];
    return true;
  }
  /// Task context. Removes the oldest entry (after peek returned true).
  void pop() { tail_.store(tail_.loadOwn() + 1U); }

  /// Any context: edges dropped because the ring was full (wrapping total).
  std::uint32_t dropped() const { return dropped_.load(); }
  static constexpr std::uint32_t capacity() { return Capacity; }

 private:
  std::array<CapturedEdge, Capacity> slots_{};
  detail::RingIndex head_;     // written by the ISR only
  detail::RingIndex tail_;     // written by the task only
  detail::RingIndex dropped_;  // written by the ISR only
};

}  // namespace rwtacho::core
