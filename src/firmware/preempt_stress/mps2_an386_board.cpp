// The stress on the MPS2-AN386 (Cortex-M4F): APB timer 1 (IRQ 9) every 40..103 cycles at 25 MHz,
// the console on UART 0 (platform/mps2_an386).
#include "pc_trampoline.hpp"
#include "rwtacho/platform/mps2_an386/board.hpp"
#include "rwtacho/platform/mps2_an386/cmsdk_timer.hpp"
#include "rwtacho/platform/mps2_an386/cmsdk_uart.hpp"
#include "rwtacho/platform/mps2_an386/nvic.hpp"
#include "stress_board.hpp"

namespace rwtacho::stress {

namespace {
namespace mps2 = platform::mps2;
constexpr mps2::CmsdkTimer kTimer{mps2::kTimer1Base};
constexpr std::uint32_t kMinPeriodCycles = 40U;
}  // namespace

void boardStart() { mps2::uart0().start(); }
bool print(const char* bytes, std::uint32_t n) { return mps2::uart0().write(bytes, n) == hal::HalStatus::Ok; }

void startStress() {
  mps2::nvicEnable(mps2::kTimer1Irq, 0x00U);
  kTimer.armIn(kMinPeriodCycles);
}

void stopStress() {
  kTimer.stop();
  mps2::nvicDisable(mps2::kTimer1Irq);
}

void ISR_rearm(std::uint32_t jitter) {
  kTimer.ISR_clear();
  kTimer.armIn(kMinPeriodCycles + jitter);
}

}  // namespace rwtacho::stress

RWTACHO_STRESS_VECTOR(Irq9_Handler)
