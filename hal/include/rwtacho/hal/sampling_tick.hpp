// Sampling tick: the periodic timer that defines the sample boundaries (every Ts).
//
// Interrupt path: the platform's timer interrupt calls, directly,
//     latch.ISR_onTick(counter.ISR_total());   // or the hardware counter register value
// on a core::TickLatch, then wakes the sampling task. Taking the counter value in the tick
// interrupt makes the sample boundary the timer's instant, not the task's start.
//
// Task side (virtual, task rate): start the timer, wait for the next tick.
#pragma once

#include <cstdint>

#include "rwtacho/hal/status.hpp"

namespace rwtacho::hal {

/// Called at every tick in interrupt context (the timer ISR, or the tick thread on a host): it
/// must be O(1) and non-blocking, typically `latch.ISR_onTick(counter.ISR_total())`
/// (ISR_total: the guard-free read; total() is the task's and may take a critical section).
using TickHandler = void (*)(void* context);

class SamplingTick {
 public:
  /// Task context, before start(). Installs the ISR-context handler (nullptr: none).
  /// Ok, Busy (running), NotSupported.
  virtual HalStatus attach(TickHandler handler, void* context) = 0;
  /// Task context, non-blocking. Starts a periodic tick of `periodUs` microseconds.
  /// Ok, Busy, InvalidArgument (period not achievable), NotSupported, IoError.
  virtual HalStatus start(std::uint32_t periodUs) = 0;
  /// Task context, non-blocking. Ok or NotStarted.
  virtual HalStatus stop() = 0;
  /// Task context, BLOCKING up to `timeoutUs` (0: poll). Returns Ok when a tick newer than
  /// `lastSeenSeq` has occurred and writes its sequence number to `seq`; Timeout otherwise;
  /// NotStarted if not running. Ticks are never queued: a late caller sees only the newest one
  /// and the gap in `seq` (the core counts it as an overrun).
  virtual HalStatus waitForTick(std::uint32_t lastSeenSeq, std::uint32_t timeoutUs, std::uint32_t& seq) = 0;

 protected:
  // Not deleted through the interface (backends are statically allocated): a protected
  // non-virtual destructor needs no deleting destructor, so no operator delete on bare metal.
  SamplingTick() = default;
  ~SamplingTick() = default;
  SamplingTick(const SamplingTick&) = default;
  SamplingTick& operator=(const SamplingTick&) = default;
};

}  // namespace rwtacho::hal
