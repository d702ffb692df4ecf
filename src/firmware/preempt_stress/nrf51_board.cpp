// The stress on QEMU's Cortex-M0 machine, the BBC micro:bit (nRF51822; the cortex-m0 preset):
// TIMER0 (IRQ 8) at 16 MHz, cleared on its compare and re-armed every 26..89 ticks (about
// 100..350 instructions), the console through semihosting (QEMU routes it to a file or stdout).
#include <cstdint>

#include "pc_trampoline.hpp"
#include "stress_board.hpp"

namespace rwtacho::stress {

namespace {
inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}
constexpr std::uintptr_t kTimer0 = 0x4000'8000U;  // nRF51 Reference Manual: TIMER0, peripheral id 8
constexpr std::uintptr_t kTasksStart = kTimer0 + 0x000U;
constexpr std::uintptr_t kTasksStop = kTimer0 + 0x004U;
constexpr std::uintptr_t kTasksClear = kTimer0 + 0x00CU;
constexpr std::uintptr_t kEventsCompare0 = kTimer0 + 0x140U;
constexpr std::uintptr_t kShorts = kTimer0 + 0x200U;
constexpr std::uintptr_t kIntenSet = kTimer0 + 0x304U;
constexpr std::uintptr_t kMode = kTimer0 + 0x504U;
constexpr std::uintptr_t kBitMode = kTimer0 + 0x508U;
constexpr std::uintptr_t kPrescaler = kTimer0 + 0x510U;
constexpr std::uintptr_t kCc0 = kTimer0 + 0x540U;
constexpr std::uint32_t kIrq = 8U;
constexpr std::uintptr_t kNvicIser = 0xE000'E100U;
constexpr std::uintptr_t kNvicIcer = 0xE000'E180U;
constexpr std::uint32_t kMinPeriodTicks = 26U;

// semihosting SYS_WRITE0: a NUL-terminated string to the debugger's console
constexpr int kSysWrite0 = 0x04;
void semihostWrite0(const char* s) {
  register int r0 __asm("r0") = kSysWrite0;
  register const char* r1 __asm("r1") = s;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
}
}  // namespace

void boardStart() {}

bool print(const char* bytes, std::uint32_t n) {
  char chunk[65] = {};
  for (std::uint32_t i = 0U; i < n; i += 64U) {
    std::uint32_t k = 0U;
    for (; k < 64U && i + k < n; ++k) {
      chunk[k] = bytes[i + k];
    }
    chunk[k] = '\0';
    semihostWrite0(chunk);
  }
  return true;
}

void startStress() {
  reg(kMode) = 0U;       // timer
  reg(kBitMode) = 3U;    // 32 bit
  reg(kPrescaler) = 0U;  // 16 MHz
  reg(kShorts) = 1U;     // COMPARE[0] -> CLEAR: each period counts from 0
  reg(kCc0) = kMinPeriodTicks;
  reg(kEventsCompare0) = 0U;
  reg(kIntenSet) = 1U << 16U;  // COMPARE[0]
  reg(kNvicIser) = 1U << kIrq;
  reg(kTasksClear) = 1U;
  reg(kTasksStart) = 1U;
}

void stopStress() {
  reg(kTasksStop) = 1U;
  reg(kNvicIcer) = 1U << kIrq;
}

void ISR_rearm(std::uint32_t jitter) {
  reg(kEventsCompare0) = 0U;
  reg(kCc0) = kMinPeriodTicks + jitter;  // the counter restarted from 0 at the compare
}

}  // namespace rwtacho::stress

RWTACHO_STRESS_VECTOR(Irq8_Handler)
