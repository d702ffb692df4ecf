// A SpeedTask with a capture path, driven the way the ISRs drive it: each edge's sequence number
// and capture value pushed into the EdgeRing (the edge ISR), each tick's counter and timer values
// passed to sampleWithCapture (the tick ISR's latch). The rigs of the capture tests and the
// accuracy benchmark's estimators run on it (tests/core, tests/accuracy).
#pragma once

#include <cstdint>

#include "capture_wheel.hpp"
#include "rwtacho/core/capture_path.hpp"
#include "rwtacho/core/speed_task.hpp"

namespace rwtacho::testing {

struct CaptureTask {
  core::EdgeRing<> ring;
  core::CapturePath path;
  core::SpeedTask<> task;
  std::uint32_t tick = 1U;  ///< the last tick's number
  core::ConfigError configured = core::ConfigError::Ok;

  explicit CaptureTask(core::CaptureTimer timer) : path(ring, timer) { task.attachCapture(&path); }
  /// Configures the task and primes it on tick 1 with that tick's counter and timer values.
  core::ConfigError start(const core::TachoConfig& c, std::uint32_t counter, std::uint32_t timerRaw) {
    configured = task.configure(c);
    task.sampleWithCapture(core::TickSample{tick, counter, true}, core::TickSample{tick, timerRaw, true});
    return configured;
  }
  /// The edge ISR: one edge (its wrapping sequence number, the captured timer value).
  void push(std::uint32_t seq, std::uint32_t captureTicks) { ring.ISR_push(seq, captureTicks); }
  /// Every edge of a sample.
  void push(const EdgeSample& s) {
    for (std::uint32_t i = 0U; i < s.edges; ++i) {
      ring.ISR_push(s.edge[i].seq, s.edge[i].captureTicks);
    }
  }
  /// The next tick, with its counter and timer values.
  const core::TachoTelemetry& sample(std::uint32_t counter, std::uint32_t timerRaw) {
    ++tick;
    return task.sampleWithCapture(core::TickSample{tick, counter, true}, core::TickSample{tick, timerRaw, true});
  }
};

}  // namespace rwtacho::testing
