// hal::TimeBase on the MPS2's CMSDK dual timer: timer 1 free-running over 32 bits at SYSCLK
// (40 ns), its wrap (every 171.8 s) counted by an interrupt to make the clock 64 bits wide.
// The edge replay schedules against the same clock (cycles32), so tick and edge times share it.
#pragma once

#include <atomic>
#include <cstdint>

#include "rwtacho/hal/time_base.hpp"

extern "C" void Irq10_Handler();

namespace rwtacho::platform::mps2 {

class Mps2TimeBase final : public hal::TimeBase {
 public:
  /// Task context, once at start (boardInit): runs the counter from 0 and enables the wrap interrupt.
  void start();
  /// Any context. Cycles since start(), 64 bits (bounded retries against the wrap interrupt).
  std::uint64_t nowCycles() const;
  /// Any context, one register read: the low 32 bits of nowCycles() (wrapping differences only).
  std::uint32_t cycles32() const;
  /// ISR context (dual-timer interrupt): one more wrap.
  void ISR_onWrap();

  std::uint64_t nowUs() const override;
  std::uint32_t resolutionNs() const override;

 private:
  std::atomic<std::uint32_t> wraps_{0U};
};

Mps2TimeBase& timeBase();

}  // namespace rwtacho::platform::mps2
