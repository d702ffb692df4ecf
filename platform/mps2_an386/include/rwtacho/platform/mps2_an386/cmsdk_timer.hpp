// The CMSDK APB timer (Arm DDI 0479C, section 4.4): a 32-bit down counter clocked by SYSCLK that
// interrupts when it reaches zero and reloads. Register layout and the few operations the sampling
// tick and the edge replay need.
#pragma once

#include <cstdint>

#include "rwtacho/platform/mps2_an386/mmio.hpp"

namespace rwtacho::platform::mps2 {

class CmsdkTimer {
 public:
  explicit constexpr CmsdkTimer(std::uintptr_t base) : regs_(base) {}

  /// Periodic: an interrupt every `cycles` SYSCLK cycles (reload cycles - 1: the counter counts
  /// reload, ..., 1, 0 and reloads).
  void startPeriodic(std::uint32_t cycles) const {
    regs_[kCtrl] = 0U;
    regs_[kReload] = cycles - 1U;
    regs_[kValue] = cycles - 1U;
    regs_[kIntClear] = 1U;
    regs_[kCtrl] = kEnable | kIrqEnable;
  }
  /// The next interrupt `cycles` cycles from now (>= 1); re-arm from its interrupt. Writes the
  /// count (VALUE) only, the reload at its maximum: QEMU 7.2 takes a RELOAD write (which also loads
  /// the count) as one extra period, so an edge armed that way fired after twice its wait
  /// (measured: 444 of 3083 replayed edges late).
  void armIn(std::uint32_t cycles) const {
    regs_[kReload] = 0xFFFF'FFFFU;
    regs_[kValue] = cycles;
    regs_[kCtrl] = kEnable | kIrqEnable;
  }
  void stop() const { regs_[kCtrl] = 0U; }
  /// ISR context: acknowledges the interrupt.
  void ISR_clear() const { regs_[kIntClear] = 1U; }

 private:
  static constexpr std::uintptr_t kCtrl = 0x0U;
  static constexpr std::uintptr_t kValue = 0x4U;
  static constexpr std::uintptr_t kReload = 0x8U;
  static constexpr std::uintptr_t kIntClear = 0xCU;
  static constexpr std::uint32_t kEnable = 1U << 0;
  static constexpr std::uint32_t kIrqEnable = 1U << 3;
  RegisterBlock regs_;
};

}  // namespace rwtacho::platform::mps2
