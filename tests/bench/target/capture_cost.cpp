// Instruction count of one sampling step with a capture estimator on a bare-metal target
// (tests/bench/target/count_capture_step.sh runs it under qemu-system-arm): the task has a
// CapturePath on a 25 MHz 32-bit capture timer and the estimator CAPTURE_KIND (1 calibrated,
// 2 T, 3 M/T); an exact wheel (tests/core/capture_wheel.hpp: P = CAPTURE_PULSES pulses moved
// +-1 deg alternately, CAPTURE_MILLIRPM, Ts 0.1 s, window CAPTURE_WINDOW) turns for
// CAPTURE_SAMPLES samples (its pattern learned), queueing each sample's edges in the ring as the
// edge ISR would; then one more SpeedTask::sampleWithCapture runs between measureBegin() and
// measureEnd().
#include <cstdint>

#include "../../core/capture_wheel.hpp"
#include "markers.hpp"
#include "rwtacho/core/capture_path.hpp"
#include "rwtacho/core/speed_task.hpp"

namespace {
namespace core = rwtacho::core;
constexpr std::uint32_t kTsUs = 100'000U;
constexpr std::int64_t kTimerHz = 25'000'000;
constexpr std::int64_t kPeriodTicks = kTimerHz / 1'000'000 * kTsUs;
using Wheel = rwtacho::testing::BasicCaptureWheel<2048U>;

std::int64_t gOffsets[CAPTURE_PULSES];
core::EdgeRing<> gRing;
core::CapturePath gPath(gRing, core::CaptureTimer{static_cast<std::uint32_t>(kTimerHz), 32U});
core::SpeedTask<> gTask;
rwtacho::testing::EdgeSample gSample;
volatile std::uint32_t gSink;

Wheel& wheel() {
  for (std::uint32_t k = 0U; k < CAPTURE_PULSES; ++k) {
    gOffsets[k] = (k % 2U == 0U) ? 1'000'000'000LL : -1'000'000'000LL;  // +-1 deg
  }
  static Wheel w(CAPTURE_PULSES, gOffsets, kPeriodTicks, 32U, 0);
  return w;
}
}  // namespace

int main() {
  core::TachoConfig c = core::defaultConfig();
  c.pulsesPerRev = CAPTURE_PULSES;
  c.samplePeriodUs = kTsUs;
  c.windowSamples = CAPTURE_WINDOW;
  c.thetaEMilliDeg = 1'000U;
  c.estimator = static_cast<core::EstimatorKind>(CAPTURE_KIND);
  gTask.attachCapture(&gPath);
  if (gTask.configure(c) != core::ConfigError::Ok) {
    return 2;
  }
  Wheel& w = wheel();
  w.setRate(static_cast<std::int64_t>(CAPTURE_MILLIRPM) * 6 * kTsUs);  // ndeg per period
  std::uint32_t tick = 1U;
  (void)gTask.sampleWithCapture(core::TickSample{tick, w.edgeTotal(), true}, core::TickSample{tick, w.tickRaw(), true});
  for (std::uint32_t n = 0U; n <= CAPTURE_SAMPLES; ++n) {
    w.turn(gSample);
    for (std::uint32_t i = 0U; i < gSample.edges; ++i) {
      gRing.ISR_push(gSample.edge[i].seq, gSample.edge[i].captureTicks);
    }
    ++tick;
    const core::TickSample counter{tick, w.edgeTotal(), true};
    const core::TickSample timer{tick, gSample.tickRaw, true};
    if (n == CAPTURE_SAMPLES) {
      measureBegin();
      gSink = gTask.sampleWithCapture(counter, timer).status;
      measureEnd();
    } else {
      gSink = gTask.sampleWithCapture(counter, timer).status;
    }
  }
  // the measured step must be a real capture estimate, not a rejected or resynced sample
  return (gSink & core::status::kCaptureEstimate) != 0U ? 0 : 3;
}
