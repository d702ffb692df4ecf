// Drives a SpeedTask from an exact edge timeline (edge_timeline.hpp) the way a tick ISR would:
// once per sampling period the counter is latched (optionally late, by a tick latency drawn
// per tick), the tick number advances, and the task steps on that snapshot. Faults change what
// the counter sees from a chosen sample on: dead pulses, every edge counted twice, a burst of
// spurious pulses per sample, a counter that sticks.
#pragma once

#include <cstdint>

#include "edge_timeline.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "test_support.hpp"

namespace rwtacho::testing {

enum class Fault : std::uint8_t { None, DeadPulses, DoubledEdges, Burst, Stuck };

inline const char* faultName(Fault f) {
  switch (f) {
    case Fault::None: return "none";
    case Fault::DeadPulses: return "dead pulses";
    case Fault::DoubledEdges: return "doubled edges";
    case Fault::Burst: return "burst";
    case Fault::Stuck: return "stuck counter";
  }
  return "?";
}

struct TachoDrive {
  core::SpeedTask<>& task;
  EdgeTimeline& wheel;
  std::uint32_t tsUs;
  std::uint8_t widthBits = 32U;
  std::uint32_t seq = 1000U;
  std::uint64_t counter = 0U;
  Fault fault = Fault::None;
  std::uint32_t burstPulses = 0U;
  std::uint32_t latencyUs = 0U;  ///< latch latency uniform in [0, latencyUs] (extremes 1 in 4)
  Rng* rng = nullptr;
  /// What the last step counted without the fault (the healthy wheel's count).
  std::int64_t lastHealthyCount = 0;

  TachoDrive(core::SpeedTask<>& t, EdgeTimeline& w, std::uint32_t ts) : task(t), wheel(w), tsUs(ts) {}

  /// One sampling period: latch (late by the drawn latency), step, move to the next period.
  const core::TachoTelemetry& tick() {
    std::uint32_t d = 0U;
    if (latencyUs != 0U && rng != nullptr) {
      const std::uint64_t pick = rng->uniform(0U, 7U);
      d = pick == 0U ? 0U : (pick == 1U ? latencyUs : static_cast<std::uint32_t>(rng->uniform(0U, latencyUs)));
    }
    const std::int64_t healthy = wheel.edgesAt(d);
    const std::int64_t live = wheel.liveEdgesAt(d);
    const std::int64_t dh = primed_ ? healthy - lastHealthy_ : 0;
    const std::int64_t dl = primed_ ? live - lastLive_ : 0;
    lastHealthy_ = healthy;
    lastLive_ = live;
    primed_ = true;
    lastHealthyCount = dh;
    switch (fault) {
      case Fault::None: counter += static_cast<std::uint64_t>(dh); break;
      case Fault::DeadPulses: counter += static_cast<std::uint64_t>(dl); break;
      case Fault::DoubledEdges: counter += 2U * static_cast<std::uint64_t>(dh); break;
      case Fault::Burst: counter += static_cast<std::uint64_t>(dh) + burstPulses; break;
      case Fault::Stuck: break;
    }
    ++seq;
    const std::uint32_t mask = widthBits >= 32U ? 0xFFFFFFFFU : ((1U << widthBits) - 1U);
    const core::TachoTelemetry& t = task.step(core::TickSample{seq, static_cast<std::uint32_t>(counter) & mask, true});
    wheel.advance(tsUs);
    return t;
  }

 private:
  bool primed_ = false;
  std::int64_t lastHealthy_ = 0;
  std::int64_t lastLive_ = 0;
};

inline bool hasBit(const core::TachoTelemetry& t, std::uint32_t bit) { return (t.status & bit) != 0U; }
inline bool flaggedBand(const core::TachoTelemetry& t) {
  return hasBit(t, core::status::kBandLow) || hasBit(t, core::status::kBandHigh);
}

}  // namespace rwtacho::testing
