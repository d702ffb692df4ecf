// The MPS2 time base: CMSDK dual timer 1, free-running, counting down from 2^32 - 1 (Arm DDI 0479C
// section 4.5: the SP804-style control register), with its wrap extended to 64 bits.
#include "rwtacho/platform/mps2_an386/time_base.hpp"

#include "rwtacho/platform/mps2_an386/board.hpp"
#include "rwtacho/platform/mps2_an386/mmio.hpp"
#include "rwtacho/platform/mps2_an386/nvic.hpp"

namespace rwtacho::platform::mps2 {

namespace {
constexpr RegisterBlock kRegs{kDualTimerBase};  // timer 1 of the dual timer
// register offsets (Arm DDI 0479C section 4.5)
constexpr std::uintptr_t kLoad = 0x00U;
constexpr std::uintptr_t kValue = 0x04U;
constexpr std::uintptr_t kControl = 0x08U;
constexpr std::uintptr_t kIntClear = 0x0CU;
constexpr std::uintptr_t kRawStatus = 0x10U;
constexpr std::uint32_t kSize32 = 1U << 1;
constexpr std::uint32_t kIrqEnable = 1U << 5;
constexpr std::uint32_t kEnable = 1U << 7;  // mode bit 6 clear: free-running
constexpr std::uint32_t kMaxReadAttempts = 4U;

Mps2TimeBase gTimeBase;
}  // namespace

Mps2TimeBase& timeBase() { return gTimeBase; }

void Mps2TimeBase::start() {
  kRegs[kControl] = 0U;
  kRegs[kLoad] = 0xFFFF'FFFFU;
  kRegs[kIntClear] = 1U;
  wraps_.store(0U, std::memory_order_relaxed);
  kRegs[kControl] = kEnable | kSize32 | kIrqEnable;
  nvicEnable(kDualTimerIrq, 0x00U);
}

std::uint32_t Mps2TimeBase::cycles32() const { return 0xFFFF'FFFFU - kRegs[kValue]; }

std::uint64_t Mps2TimeBase::nowCycles() const {
  std::uint64_t t = 0U;
  for (std::uint32_t attempt = 0U; attempt < kMaxReadAttempts; ++attempt) {
    const std::uint32_t hi = wraps_.load(std::memory_order_acquire);
    const std::uint32_t lo = cycles32();
    const bool wrapPending = (kRegs[kRawStatus] & 1U) != 0U;
    if (hi == wraps_.load(std::memory_order_acquire)) {
      // a wrap the interrupt has not counted yet (read from an equal or higher priority): the
      // counter is already past it, so lo is small
      const std::uint32_t uncounted = (wrapPending && lo < 0x8000'0000U) ? 1U : 0U;
      return (std::uint64_t{hi + uncounted} << 32U) | lo;
    }
    t = (std::uint64_t{hi} << 32U) | lo;
  }
  return t;
}

void Mps2TimeBase::ISR_onWrap() {
  kRegs[kIntClear] = 1U;
  wraps_.store(wraps_.load(std::memory_order_relaxed) + 1U, std::memory_order_release);
}

std::uint64_t Mps2TimeBase::nowUs() const { return nowCycles() / kCyclesPerUs; }
std::uint32_t Mps2TimeBase::resolutionNs() const { return 1'000'000'000U / kSysClkHz; }

}  // namespace rwtacho::platform::mps2

extern "C" void Irq10_Handler() { rwtacho::platform::mps2::timeBase().ISR_onWrap(); }
