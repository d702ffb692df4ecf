// What the stress needs from its board (one file per board: mps2_an386_board.cpp, nrf51_board.cpp):
// a console, and a fast timer whose interrupt enters rwtacho_stress_onInterrupt (stress_interrupt.cpp)
// with the interrupted PC.
#pragma once

#include <cstdint>

extern "C" void rwtacho_stress_onInterrupt(std::uint32_t interruptedPc);

namespace rwtacho::stress {

/// Task context, first: the console.
void boardStart();
/// Task context: writes n bytes to the console; false on a failure.
bool print(const char* bytes, std::uint32_t n);
/// Task context: the first stress interrupt soon; each re-arms the next (ISR_rearm).
void startStress();
/// Task context: no more stress interrupts.
void stopStress();
/// ISR context, first thing in the stress interrupt: acknowledges it and arms the next one
/// `jitter` (0..63) timer steps beyond the board's minimum period.
void ISR_rearm(std::uint32_t jitter);

}  // namespace rwtacho::stress
