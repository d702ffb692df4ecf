// UART 0 transmit, polled (cmsdk_uart.hpp).
#include "rwtacho/platform/mps2_an386/cmsdk_uart.hpp"

#include "rwtacho/platform/mps2_an386/board.hpp"
#include "rwtacho/platform/mps2_an386/mmio.hpp"

namespace rwtacho::platform::mps2 {

namespace {
constexpr RegisterBlock kRegs{kUart0Base};
// register offsets (Arm DDI 0479C section 4.3)
constexpr std::uintptr_t kData = 0x00U;
constexpr std::uintptr_t kState = 0x04U;
constexpr std::uintptr_t kCtrl = 0x08U;
constexpr std::uintptr_t kBaudDiv = 0x10U;
constexpr std::uint32_t kTxFull = 1U << 0;
constexpr std::uint32_t kTxEnable = 1U << 0;
constexpr std::uint32_t kBaudDivisor = 217U;  // 25 MHz / 217: 115 200 baud (the UART's minimum is 16)
constexpr CmsdkUart kUart0{};
}  // namespace

const CmsdkUart& uart0() { return kUart0; }

void CmsdkUart::start() const {
  kRegs[kBaudDiv] = kBaudDivisor;
  kRegs[kCtrl] = kTxEnable;
}

hal::HalStatus CmsdkUart::write(const char* bytes, std::uint32_t n) const {
  for (std::uint32_t i = 0U; i < n; ++i) {
    std::uint32_t spins = 0U;
    for (; spins < kMaxSpins && (kRegs[kState] & kTxFull) != 0U; ++spins) {
    }
    if (spins == kMaxSpins) {
      return hal::HalStatus::IoError;
    }
    kRegs[kData] = static_cast<std::uint8_t>(bytes[i]);
  }
  return hal::HalStatus::Ok;
}

}  // namespace rwtacho::platform::mps2
