// The stress interrupt's work, whatever the board: re-armed at a pseudo-random period (the board
// maps 0..63 to its timer: about 100..260 instructions of the task under QEMU's -icount
// shift=4), so it lands on every instruction of the task's read and step paths in turn. Each one
// is a tacho edge with a capture time, every kEdgesPerTick-th also a sampling tick: the core's
// two ISR entries, called exactly as a board's handlers call them.
#include <cstdint>

#include "channel.hpp"
#include "stress_board.hpp"
#include "tally.hpp"

namespace rwtacho::stress {

namespace {
std::uint32_t gLcg = 0x1234'5678U;

std::uint32_t nextJitter() {
  gLcg = gLcg * 1'664'525U + 1'013'904'223U;  // Numerical Recipes LCG; the top bits vary fastest
  return gLcg >> 26U;                         // 0..63
}

void mark(volatile std::uint32_t* bits, std::uint32_t pc, Tally& t) {
  const std::uint32_t half = pc / 2U;
  if (half >= kPcWords * 32U) {
    t.pcOutside = t.pcOutside + 1U;
    return;
  }
  bits[half / 32U] = bits[half / 32U] | (1U << (half % 32U));
}
}  // namespace

}  // namespace rwtacho::stress

extern "C" void rwtacho_stress_onInterrupt(std::uint32_t interruptedPc) {
  using namespace rwtacho::stress;
  ISR_rearm(nextJitter());
  Tally& t = tally();
  if (t.inRead != 0U) {
    t.readsPreempted = t.readsPreempted + 1U;
    mark(t.readPcs, interruptedPc, t);
  }
  if (t.inStep != 0U) {
    t.stepsPreempted = t.stepsPreempted + 1U;
    mark(t.stepPcs, interruptedPc, t);
  }
  const std::uint32_t e = t.edges + 1U;
  t.edges = e;
  counter().ISR_onEdgeCaptured(e * kCaptureStep);
  if (e % kEdgesPerTick == 0U) {
    const std::uint32_t k = t.ticks + 1U;
    t.tickTotal[k % kRing] = e;  // recorded before the tick is published
    t.ticks = k;
    latch().ISR_onTick(counter().ISR_total());
  }
  t.interrupts = t.interrupts + 1U;
}
