// Starting and stopping the stress interrupt (stress_isr.cpp).
#pragma once

namespace rwtacho::stress {

/// Task context: the first stress interrupt in 40..103 cycles; each re-arms the next.
void startStress();
/// Task context: no more stress interrupts.
void stopStress();

}  // namespace rwtacho::stress
