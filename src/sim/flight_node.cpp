#include "rwtacho/sim/flight_node.hpp"

namespace rwtacho::sim {

FlightNode::FlightNode(const core::TachoConfig& cfg) {
  configError_ = task_.configure(cfg);
  mask_ = cfg.counterWidthBits >= 32U ? 0xFFFFFFFFU : ((1U << cfg.counterWidthBits) - 1U);
}

void FlightNode::tickIsr(void* self) {
  auto* n = static_cast<FlightNode*>(self);
  n->latch_.ISR_onTick(n->counter_.ISR_total() & n->mask_);
}

hal::HalStatus FlightNode::attachTick(hal::SamplingTick& tick) { return tick.attach(&FlightNode::tickIsr, this); }

hal::HalStatus FlightNode::run(hal::SamplingTick& tick, std::size_t maxSteps, std::uint32_t timeoutUs,
                               const std::function<void(const core::TachoTelemetry&)>& onTelemetry) {
  std::uint32_t seq = 0U;
  hal::HalStatus st = hal::HalStatus::Ok;
  for (std::size_t step = 0; step < maxSteps; ++step) {
    st = tick.waitForTick(seq, timeoutUs, seq);
    if (st != hal::HalStatus::Ok) {
      return st;
    }
    if (step == stallAt_) {
      // the task is late: further ticks pass before it reads the latch
      for (std::uint32_t i = 0; i < stallTicks_; ++i) {
        st = tick.waitForTick(seq, timeoutUs, seq);
        if (st != hal::HalStatus::Ok) {
          return st;
        }
      }
    }
    const core::TachoTelemetry& t = task_.step(latch_.read());
    if (onTelemetry) {
      onTelemetry(t);
    }
  }
  return st;
}

}  // namespace rwtacho::sim
