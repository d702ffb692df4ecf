// Tacho edge counting: the interrupt side of the flight core.
//
//   tacho edge --ISR--> PulseCounter::ISR_onEdge()            (wrapping 32-bit total, O(1))
//   tick timer --ISR--> TickLatch::ISR_onTick(counter.ISR_total())  (publishes tick number + total)
//   sampling task -----> TickLatch::read() -> SpeedTask::step()
//
// Both interrupts do one load and one or two stores and nothing else: no division, no branch
// on data. All arithmetic happens in the task (F Prime ActiveRateGroup, moteus ISR split).
// On OBCs that count pulses in a timer or FPGA register, the tick ISR latches that register's
// value instead (TachoConfig::counterWidthBits = 8, 16 or 32) and PulseCounter is not used.
#pragma once

#include <cstdint>

#include "rwtacho/core/sync.hpp"

namespace rwtacho::core {

/// Counts tacho edges. Optionally latches a capture-timer timestamp per edge (for the T and M/T
/// methods, ../shared/ROADMAP.md); the timestamp and the total are read as one snapshot.
#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32
template <typename Sync = AtomicSync>
#else
template <typename Sync>  // no lock-free atomics: the platform names its CriticalSectionSync
#endif
class PulseCounter {
 public:
  /// ISR context (tacho edge). O(1): one load and one store. The total wraps at 2^32; the task
  /// takes wrapping differences (fx::wrappingDelta), so wrap is harmless.
  void ISR_onEdge() { total_.ISR_increment(); }

  /// ISR context (tacho edge with a capture timer). `captureTicks` is the timer value latched by
  /// hardware at the edge. O(1): publishes (total+1, captureTicks) together.
  void ISR_onEdgeCaptured(std::uint32_t captureTicks) {
    // Single writer: reading back our own value needs no acquire and no critical section.
    const std::uint32_t next = total_.ISR_loadOwn() + 1U;
    total_.ISR_store(next);
    captured_.ISR_store(WordPair{next, captureTicks});
  }

  /// ISR context (the sampling-tick interrupt): the wrapping total of edges so far, read without
  /// the task's critical section (the tick ISR's `latch.ISR_onTick(counter.ISR_total())`).
  std::uint32_t ISR_total() const { return total_.ISR_load(); }

  /// Task context: the wrapping total of edges so far (CriticalSectionSync: under the guard).
  std::uint32_t total() const { return total_.load(); }

  /// Task context: the total at the last captured edge and that edge's capture time.
  PairRead lastCapture() const { return captured_.load(); }

 private:
  typename Sync::Word total_;
  typename Sync::Pair captured_;
};

/// What the sampling tick publishes: which tick it was, and the counter value at that instant.
struct TickSample {
  std::uint32_t tickSeq;     ///< tick number, wraps at 2^32
  std::uint32_t counterRaw;  ///< counter value latched in the tick ISR (software or hardware)
  bool consistent;           ///< false if the snapshot read was torn (flagged by the task)
};

/// The sampling tick's latch: taking the counter value in the tick interrupt makes the sample
/// boundary the timer's instant, not the moment the task happens to run.
#if RWTACHO_HAVE_LOCK_FREE_ATOMIC32
template <typename Sync = AtomicSync>
#else
template <typename Sync>  // no lock-free atomics: the platform names its CriticalSectionSync
#endif
class TickLatch {
 public:
  /// ISR context (sampling timer). O(1). `counterRaw` is PulseCounter::ISR_total() (never
  /// total(), the task-side read) or the hardware counter register.
  void ISR_onTick(std::uint32_t counterRaw) {
    seq_ = seq_ + 1U;  // owned by the ISR
    pair_.ISR_store(WordPair{seq_, counterRaw});
  }

  /// Task context, non-blocking, bounded retries.
  TickSample read() const {
    const PairRead r = pair_.load();
    return TickSample{r.value.a, r.value.b, r.ok};
  }

 private:
  std::uint32_t seq_ = 0U;  // written only by ISR_onTick
  typename Sync::Pair pair_;
};

}  // namespace rwtacho::core
