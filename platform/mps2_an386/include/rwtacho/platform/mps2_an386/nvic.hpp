// The Cortex-M interrupt controller (NVIC, ARMv7-M architecture registers): enable an external
// interrupt with a priority; and the masked check-then-sleep the sampling task waits with.
#pragma once

#include <cstdint>

#include "rwtacho/platform/mps2_an386/mmio.hpp"

namespace rwtacho::platform::mps2 {

inline constexpr std::uintptr_t kNvicIser = 0xE000'E100U;  ///< set-enable, one bit per interrupt
inline constexpr std::uintptr_t kNvicIcer = 0xE000'E180U;  ///< clear-enable
inline constexpr std::uintptr_t kNvicIpr = 0xE000'E400U;   ///< priority, one byte per interrupt

/// Task context, at start. `priority` is the upper bits of the byte (AN386: 3 bits), 0 highest.
inline void nvicEnable(std::uint32_t irq, std::uint8_t priority) {
  volatile std::uint32_t& ipr = reg(kNvicIpr + (irq & ~3U));
  const std::uint32_t shift = (irq & 3U) * 8U;
  ipr = (ipr & ~(0xFFU << shift)) | (std::uint32_t{priority} << shift);
  reg(kNvicIser + (irq / 32U) * 4U) = 1U << (irq % 32U);
}

inline void nvicDisable(std::uint32_t irq) { reg(kNvicIcer + (irq / 32U) * 4U) = 1U << (irq % 32U); }

/// Task context: masks interrupts (PRIMASK). A pending interrupt still ends sleepUntilInterrupt.
inline void maskInterrupts() { __asm volatile("cpsid i" ::: "memory"); }
inline void unmaskInterrupts() { __asm volatile("cpsie i" ::: "memory"); }
/// Task context, interrupts masked: sleeps until an interrupt is pending (WFI ends on one even
/// while PRIMASK masks it: ARMv7-M B1.5.19), so a condition checked under the mask cannot be
/// missed. The DSB first lets pending writes land.
inline void sleepUntilInterrupt() { __asm volatile("dsb\n\twfi" ::: "memory"); }

}  // namespace rwtacho::platform::mps2
