// hal::SamplingTick on the MPS2's CMSDK APB timer 0: a periodic interrupt every Ts that calls the
// firmware's ISR_onSamplingTick (isr_hooks.hpp) and wakes the task. attach() is not supported:
// the interrupt's work is bound at link time, not through a TickHandler pointer.
#pragma once

#include <atomic>
#include <cstdint>

#include "rwtacho/hal/sampling_tick.hpp"

extern "C" void Irq8_Handler();

namespace rwtacho::platform::mps2 {

class Mps2SamplingTick final : public hal::SamplingTick {
 public:
  /// NotSupported: the tick interrupt calls ISR_onSamplingTick (isr_hooks.hpp), bound at link time.
  hal::HalStatus attach(hal::TickHandler handler, void* context) override;
  /// Ok, Busy (running), InvalidArgument (0 or over 2^32 cycles: periodUs > 171 798 691).
  hal::HalStatus start(std::uint32_t periodUs) override;
  hal::HalStatus stop() override;
  /// Sleeps (WFI) until a tick newer than lastSeenSeq or the timeout; at most kMaxWakeups wake-ups.
  hal::HalStatus waitForTick(std::uint32_t lastSeenSeq, std::uint32_t timeoutUs, std::uint32_t& seq) override;

  /// ISR context (timer 0 interrupt).
  void ISR_onTimer();

  /// Time base cycles (cycles32) when start() set the timer going: tick n is due
  /// startCycles() + n * Ts (telemetry consumers use it to line ticks up with edges).
  std::uint32_t startCycles() const { return startCycles_; }

  /// Interrupt wake-ups one waitForTick may sleep through before it reports Timeout (edges wake
  /// the task too: 2^20 covers 2 s at the fastest pulse rate the core accepts, 140 kHz).
  static constexpr std::uint32_t kMaxWakeups = 1U << 20;

 private:
  std::atomic<std::uint32_t> seq_{0U};
  std::uint32_t startCycles_ = 0U;
  bool running_ = false;
};

Mps2SamplingTick& samplingTick();

}  // namespace rwtacho::platform::mps2
