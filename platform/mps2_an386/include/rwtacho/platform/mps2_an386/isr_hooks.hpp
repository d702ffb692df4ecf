// What the firmware does in the board's interrupts, bound at link time: the platform's interrupt
// handlers call these directly (no function pointer on the interrupt path, so the stack proof
// follows every call: tests/checks/check_callgraph.py). The firmware defines both, typically
//     void ISR_onSamplingTick() { latch.ISR_onTick(counter.ISR_total()); }
//     void ISR_onTachoEdge() { counter.ISR_onEdge(); }
// A firmware that leaves one out does not link.
#pragma once

namespace rwtacho::platform::mps2 {

/// ISR context (timer 0, the sampling tick), before the task is woken. O(1), non-blocking.
void ISR_onSamplingTick();
/// ISR context (the tacho edge interrupt). O(1), non-blocking.
void ISR_onTachoEdge();

}  // namespace rwtacho::platform::mps2
