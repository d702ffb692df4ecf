// The tacho edge input of the emulated MPS2: QEMU has no tacho, so CMSDK APB timer 1 replays one.
// It is loaded with the edge times of a wheel (SYSCLK cycles after start) and raises its interrupt
// at each: the handler calls the firmware's ISR_onTachoEdge (isr_hooks.hpp), exactly where a board
// with a real tacho would call it from its GPIO or capture interrupt, and arms the timer for the
// next edge against the time base (absolute times: interrupt latency never accumulates).
#pragma once

#include <atomic>
#include <cstdint>

#include "rwtacho/hal/edge_input.hpp"

extern "C" void Irq9_Handler();

namespace rwtacho::platform::mps2 {

class Mps2EdgeReplay final : public hal::EdgeInputControl {
 public:
  /// Task context, before start(): `count` edge times, non-decreasing, in SYSCLK cycles after
  /// start() (each < 2^31 cycles after the one before). InvalidArgument for none; Busy if running.
  hal::HalStatus load(const std::uint32_t* edgeCycles, std::uint32_t count);
  /// Ok, Busy (running), NotStarted (nothing loaded).
  hal::HalStatus start() override;
  hal::HalStatus stop() override;
  hal::EdgeInputCaps caps() const override { return hal::EdgeInputCaps{false, 0U, 0U}; }

  /// ISR context (timer 1 interrupt).
  void ISR_onTimer();

  /// Time base cycles (cycles32) at start(): edge i is due at origin() + edgeCycles[i].
  std::uint32_t origin() const { return origin_; }
  /// Edges replayed so far, and how many of them were armed after their due time (0 when the
  /// interrupt kept up: each then fired within a few cycles of its time).
  std::uint32_t fired() const { return fired_.load(std::memory_order_acquire); }
  std::uint32_t late() const { return late_.load(std::memory_order_acquire); }

 private:
  void armNext();

  const std::uint32_t* edges_ = nullptr;
  std::uint32_t count_ = 0U;
  std::uint32_t next_ = 0U;
  std::uint32_t origin_ = 0U;
  std::atomic<std::uint32_t> fired_{0U};
  std::atomic<std::uint32_t> late_{0U};
  bool running_ = false;
};

Mps2EdgeReplay& edgeReplay();

}  // namespace rwtacho::platform::mps2
