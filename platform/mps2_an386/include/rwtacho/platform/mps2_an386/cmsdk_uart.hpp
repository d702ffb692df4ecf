// Telemetry out of the MPS2: the CMSDK APB UART 0 (Arm DDI 0479C section 4.3), transmit only,
// polled. QEMU connects it to its first serial port (-serial).
#pragma once

#include <cstdint>

#include "rwtacho/hal/status.hpp"

namespace rwtacho::platform::mps2 {

class CmsdkUart {
 public:
  /// Task context, once (boardInit): baud divider and transmitter on.
  void start() const;
  /// Task context: writes `n` bytes, waiting for room in the transmit buffer. IoError when the
  /// transmitter stays full for kMaxSpins polls (a stuck line loses the rest, never hangs).
  hal::HalStatus write(const char* bytes, std::uint32_t n) const;

  static constexpr std::uint32_t kMaxSpins = 100'000U;
};

const CmsdkUart& uart0();

}  // namespace rwtacho::platform::mps2
