// The Arm MPS2 board with the AN386 FPGA image (Cortex-M4), as QEMU emulates it
// (`qemu-system-arm -M mps2-an386`): where its peripherals sit, which interrupt each raises, and
// its clock. Only what this platform uses; every address is from the AN386 memory map.
#pragma once

#include <cstdint>

namespace rwtacho::platform::mps2 {

/// SYSCLK, which clocks the CPU, the APB timers, the dual timer and the UARTs: 25 MHz.
inline constexpr std::uint32_t kSysClkHz = 25'000'000U;
inline constexpr std::uint32_t kCyclesPerUs = kSysClkHz / 1'000'000U;
static_assert(kSysClkHz % 1'000'000U == 0U, "microseconds are a whole number of cycles");

// APB peripherals
inline constexpr std::uintptr_t kTimer0Base = 0x4000'0000U;     ///< CMSDK APB timer 0: the sampling tick
inline constexpr std::uintptr_t kTimer1Base = 0x4000'1000U;     ///< CMSDK APB timer 1: the tacho edge replay
inline constexpr std::uintptr_t kDualTimerBase = 0x4000'2000U;  ///< CMSDK dual timer: the time base
inline constexpr std::uintptr_t kUart0Base = 0x4000'4000U;      ///< CMSDK APB UART 0: telemetry

// External interrupt numbers (NVIC), AN386: UART0 RX 0 / TX 1, timers 8 and 9, dual timer 10
inline constexpr std::uint32_t kTimer0Irq = 8U;
inline constexpr std::uint32_t kTimer1Irq = 9U;
inline constexpr std::uint32_t kDualTimerIrq = 10U;

}  // namespace rwtacho::platform::mps2
