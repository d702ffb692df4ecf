// The replayed tacho line: timer 1 armed for each edge time in turn (edge_replay.hpp).
#include "rwtacho/platform/mps2_an386/edge_replay.hpp"

#include "rwtacho/platform/mps2_an386/board.hpp"
#include "rwtacho/platform/mps2_an386/cmsdk_timer.hpp"
#include "rwtacho/platform/mps2_an386/isr_hooks.hpp"
#include "rwtacho/platform/mps2_an386/nvic.hpp"
#include "rwtacho/platform/mps2_an386/time_base.hpp"
#include "rwtacho/platform/mps2_an386/timer_irq.hpp"

namespace rwtacho::platform::mps2 {

namespace {
constexpr TimerIrq kTimer{CmsdkTimer{kTimer1Base}, kTimer1Irq};
constexpr std::uint8_t kEdgePriority = 0x20U;  // below the tick: the tick may preempt an edge
constexpr std::uint32_t kLeadCycles = 2'500U;  // 100 us from start() to edge time 0
Mps2EdgeReplay gReplay;
}  // namespace

Mps2EdgeReplay& edgeReplay() { return gReplay; }

hal::HalStatus Mps2EdgeReplay::load(const std::uint32_t* edgeCycles, std::uint32_t count) {
  if (running_) {
    return hal::HalStatus::Busy;
  }
  if (edgeCycles == nullptr || count == 0U) {
    return hal::HalStatus::InvalidArgument;
  }
  edges_ = edgeCycles;
  count_ = count;
  return hal::HalStatus::Ok;
}

hal::HalStatus Mps2EdgeReplay::start() {
  if (running_) {
    return hal::HalStatus::Busy;
  }
  if (edges_ == nullptr) {
    return hal::HalStatus::NotStarted;
  }
  running_ = true;
  next_ = 0U;
  origin_ = timeBase().cycles32() + kLeadCycles;
  nvicEnable(kTimer.irq, kEdgePriority);
  armNext();
  return hal::HalStatus::Ok;
}

hal::HalStatus Mps2EdgeReplay::stop() { return kTimer.stop(running_); }

void Mps2EdgeReplay::armNext() {
  const std::uint32_t due = origin_ + edges_[next_];
  std::uint32_t wait = due - timeBase().cycles32();  // wrapping: >= 2^31 means already past
  if (wait == 0U || wait >= 0x8000'0000U) {
    late_.store(late_.load(std::memory_order_relaxed) + 1U, std::memory_order_release);
    wait = 1U;
  }
  kTimer.timer.armIn(wait);
}

void Mps2EdgeReplay::ISR_onTimer() {
  kTimer.timer.ISR_clear();
  ISR_onTachoEdge();
  fired_.store(fired_.load(std::memory_order_relaxed) + 1U, std::memory_order_release);
  next_ = next_ + 1U;
  if (next_ >= count_) {
    kTimer.timer.stop();  // the wheel's recording is over: no more edges
    return;
  }
  armNext();
}

}  // namespace rwtacho::platform::mps2

extern "C" void Irq9_Handler() { rwtacho::platform::mps2::edgeReplay().ISR_onTimer(); }
