// Bringing the MPS2-AN386 up: the time base running and the telemetry UART on. The sampling tick
// and the edge input start later, when the firmware has configured its channel.
#pragma once

namespace rwtacho::platform::mps2 {

/// Task context, once, first thing in main (the runtime has copied .data, zeroed .bss and
/// enabled the FPU before main).
void boardInit();

}  // namespace rwtacho::platform::mps2
