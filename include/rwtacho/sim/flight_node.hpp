// The OBC application around the flight core: the edge ISR counts, the tick ISR latches the
// counter, the sampling task steps. The same loop runs against any hal::SamplingTick: the
// simulated bench (simulated time) or the host timer thread with a real-time edge source.
#pragma once

#include <cstdint>
#include <functional>

#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/hal/sampling_tick.hpp"
#include "rwtacho/sim/sim_hal.hpp"

namespace rwtacho::sim {

class FlightNode {
 public:
  /// Configures the task; a counter narrower than 32 bits is emulated by masking the latched
  /// value, as a hardware counter register of that width would read.
  explicit FlightNode(const core::TachoConfig& cfg);
  core::ConfigError configError() const { return configError_; }

  EdgeHook edgeHook() { return edgeHookFor(counter_); }
  /// Installs the tick ISR on `tick` (before tick.start()).
  hal::HalStatus attachTick(hal::SamplingTick& tick);
  /// Task loop: waits for each tick and steps the task, up to maxSteps steps or until the tick
  /// source times out (the end of a simulated run). Returns the last wait status.
  hal::HalStatus run(hal::SamplingTick& tick, std::size_t maxSteps, std::uint32_t timeoutUs,
                     const std::function<void(const core::TachoTelemetry&)>& onTelemetry);
  /// Stall the task once for `ticks` extra ticks (fault injection: the task runs late).
  void injectStall(std::size_t atStep, std::uint32_t ticks) {
    stallAt_ = atStep;
    stallTicks_ = ticks;
  }
  const core::SpeedTask<>& task() const { return task_; }
  std::uint32_t edgesCounted() const { return counter_.total(); }

 private:
  static void tickIsr(void* self);
  core::PulseCounter<> counter_;
  core::TickLatch<> latch_;
  core::SpeedTask<> task_;
  core::ConfigError configError_ = core::ConfigError::Ok;
  std::uint32_t mask_ = 0xFFFFFFFFU;
  std::size_t stallAt_ = SIZE_MAX;
  std::uint32_t stallTicks_ = 0U;
};

}  // namespace rwtacho::sim
