// The MPS2 sampling tick: timer 0 periodic at Ts; its interrupt runs the firmware's tick hook
// (the counter latch) first, then publishes the tick to the waiting task.
#include "rwtacho/platform/mps2_an386/sampling_tick.hpp"

#include "rwtacho/platform/mps2_an386/board.hpp"
#include "rwtacho/platform/mps2_an386/cmsdk_timer.hpp"
#include "rwtacho/platform/mps2_an386/isr_hooks.hpp"
#include "rwtacho/platform/mps2_an386/nvic.hpp"
#include "rwtacho/platform/mps2_an386/time_base.hpp"
#include "rwtacho/platform/mps2_an386/timer_irq.hpp"

namespace rwtacho::platform::mps2 {

namespace {
constexpr TimerIrq kTimer{CmsdkTimer{kTimer0Base}, kTimer0Irq};
constexpr std::uint8_t kTickPriority = 0x00U;  // highest: the sample boundary is the timer's instant
Mps2SamplingTick gTick;
}  // namespace

Mps2SamplingTick& samplingTick() { return gTick; }

hal::HalStatus Mps2SamplingTick::attach(hal::TickHandler, void*) { return hal::HalStatus::NotSupported; }

hal::HalStatus Mps2SamplingTick::start(std::uint32_t periodUs) {
  if (running_) {
    return hal::HalStatus::Busy;
  }
  if (periodUs == 0U || periodUs > 0xFFFF'FFFFU / kCyclesPerUs) {
    return hal::HalStatus::InvalidArgument;
  }
  running_ = true;
  startCycles_ = timeBase().cycles32();
  kTimer.timer.startPeriodic(periodUs * kCyclesPerUs);
  nvicEnable(kTimer.irq, kTickPriority);
  return hal::HalStatus::Ok;
}

hal::HalStatus Mps2SamplingTick::stop() { return kTimer.stop(running_); }

hal::HalStatus Mps2SamplingTick::waitForTick(std::uint32_t lastSeenSeq, std::uint32_t timeoutUs, std::uint32_t& seq) {
  if (!running_) {
    return hal::HalStatus::NotStarted;
  }
  const std::uint64_t deadline = timeBase().nowCycles() + std::uint64_t{timeoutUs} * kCyclesPerUs;
  for (std::uint32_t wake = 0U; wake < kMaxWakeups; ++wake) {
    maskInterrupts();  // check and sleep under the mask: a tick in between still ends the WFI
    const std::uint32_t s = seq_.load(std::memory_order_acquire);
    if (s != lastSeenSeq) {
      unmaskInterrupts();
      seq = s;
      return hal::HalStatus::Ok;
    }
    if (timeoutUs == 0U || timeBase().nowCycles() >= deadline) {
      unmaskInterrupts();
      return hal::HalStatus::Timeout;
    }
    sleepUntilInterrupt();
    unmaskInterrupts();  // the pending interrupt is taken here
  }
  return hal::HalStatus::Timeout;
}

void Mps2SamplingTick::ISR_onTimer() {
  kTimer.timer.ISR_clear();
  ISR_onSamplingTick();
  seq_.store(seq_.load(std::memory_order_relaxed) + 1U, std::memory_order_release);
}

}  // namespace rwtacho::platform::mps2

extern "C" void Irq8_Handler() { rwtacho::platform::mps2::samplingTick().ISR_onTimer(); }
