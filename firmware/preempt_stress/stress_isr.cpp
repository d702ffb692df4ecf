// The stress interrupt: APB timer 1, re-armed at a pseudo-random 40..103 cycles (100..260
// instructions of the task under QEMU's -icount shift=4), so it lands on every instruction of the
// task's read and step paths in turn. Each one is a tacho edge with a capture time, every
// kEdgesPerTick-th also a sampling tick: the core's two ISR entries, called exactly as the board's
// handlers call them. The handler first takes the interrupted PC from the exception frame.
#include "stress_isr.hpp"

#include <cstdint>

#include "channel.hpp"
#include "rwtacho/platform/mps2_an386/board.hpp"
#include "rwtacho/platform/mps2_an386/cmsdk_timer.hpp"
#include "tally.hpp"

extern "C" void Irq9_Handler();
extern "C" void rwtacho_stress_onInterrupt(std::uint32_t interruptedPc);

namespace rwtacho::stress {

namespace {
constexpr platform::mps2::CmsdkTimer kTimer{platform::mps2::kTimer1Base};
constexpr std::uint32_t kMinPeriodCycles = 40U;
std::uint32_t gLcg = 0x1234'5678U;

std::uint32_t nextPeriod() {
  gLcg = gLcg * 1'664'525U + 1'013'904'223U;  // Numerical Recipes LCG; the top bits vary fastest
  return kMinPeriodCycles + (gLcg >> 26U);    // 40..103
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

void startStress() { kTimer.armIn(nextPeriod()); }
void stopStress() { kTimer.stop(); }

}  // namespace rwtacho::stress

// Naked: no prologue, so the main stack pointer still points at the hardware's exception frame,
// whose seventh word is the interrupted PC (the task runs on MSP; with the FPU context the
// frame only grows above that word).
extern "C" __attribute__((naked)) void Irq9_Handler() {
  __asm volatile(
      "mrs r0, msp\n\t"
      "ldr r0, [r0, #24]\n\t"
      "b rwtacho_stress_onInterrupt\n\t");
}

extern "C" void rwtacho_stress_onInterrupt(std::uint32_t interruptedPc) {
  using namespace rwtacho::stress;
  kTimer.ISR_clear();
  kTimer.armIn(nextPeriod());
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
