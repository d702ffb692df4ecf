// Callgrind driver: instructions per ISR call and per sampling step, for one window length.
//
// Usage (under valgrind, see run_callgrind.py):
//   valgrind --tool=callgrind --collect-atstart=no callgrind_driver WINDOW [CALLS [PULSES]]
// Each phase runs CALLS calls of one entry point between CALLGRIND_TOGGLE_COLLECT client
// requests and dumps its own profile (CALLGRIND_DUMP_STATS_AT("phase")); run_callgrind.py divides
// each dump's instruction total by CALLS and subtracts the "baseline" phase (the loop and the
// call of an empty noinline function), which gives instructions per call of the entry point.
// The step is measured in steady state (window full, healthy counts), the same data for every
// window length, so any growth with the window would be the estimator's.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <valgrind/callgrind.h>

#include "rwtacho/core/calibrated_estimator.hpp"
#include "rwtacho/core/capture_path.hpp"
#include "rwtacho/core/moving_average.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"

namespace {

using rwtacho::core::PulseCounter;
using rwtacho::core::SpeedTask;
using rwtacho::core::TickLatch;
using rwtacho::core::TickSample;

PulseCounter<> gCounter;
TickLatch<> gLatch;
SpeedTask<> gTask;
rwtacho::core::MovingWindow<rwtacho::core::cfg::kMaxWindow> gWindow;
std::uint32_t gSeq = 0U;
std::uint32_t gRaw = 0U;
volatile std::uint32_t gSink = 0U;

__attribute__((noinline)) void callEmpty() { __asm__ volatile("" ::: "memory"); }
__attribute__((noinline)) void callOnEdge() { gCounter.ISR_onEdge(); }
__attribute__((noinline)) void callOnEdgeCaptured() { gCounter.ISR_onEdgeCaptured(gRaw++); }
__attribute__((noinline)) void callOnTick() { gLatch.ISR_onTick(gRaw); }
__attribute__((noinline)) void callStep() {
  gRaw += 30U + (gSeq & 1U);  // 1000-1017 rpm at P 18, Ts 0.1 s: healthy, never flagged
  gSink = gTask.step(TickSample{++gSeq, gRaw, true}).status;
}
__attribute__((noinline)) void callPush() { gWindow.push(30U + (gSeq++ & 1U), 1U); }

// The calibrated estimator's sampling step: 8 captured edges per sample (ideal pulses at constant
// speed, so it learns on every edge), then the end of the sample. Steady state: every pulse
// learned, the window full.
rwtacho::core::CalibratedEstimator gCal;
constexpr std::uint32_t kCalEdgesPerSample = 8U;
constexpr std::uint32_t kCalPeriodTicks = 100'000U;  // 0.1 s at 1 MHz
std::uint32_t gCalSeq = 0U;
std::uint32_t gCalTick = 0U;
__attribute__((noinline)) void callCalStep() {
  gCal.beginSample(rwtacho::core::Rotation::Forward, true);
  for (std::uint32_t i = 1U; i <= kCalEdgesPerSample; ++i) {
    ++gCalSeq;
    gCal.onEdge(rwtacho::core::CapturedEdge{gCalSeq, gCalTick + i * (kCalPeriodTicks / kCalEdgesPerSample) - 7U});
  }
  gCalTick += kCalPeriodTicks;
  gCal.endSample(kCalEdgesPerSample, 1U, gCalTick);
  gSink = static_cast<std::uint32_t>(gCal.estimate().xQ16);
}

// The SpeedTask step with each capture estimator configured (the flight path: the edge ring
// filled as the edge ISR does, the tick's counter and timer values), the same 8 edges per sample.
struct CaptureTask {
  rwtacho::core::EdgeRing<> ring;
  rwtacho::core::CapturePath path{ring, rwtacho::core::CaptureTimer{1'000'000U, 32U}};
  SpeedTask<> task;
  std::uint32_t seq = 0U;
  std::uint32_t tickTime = 0U;
  std::uint32_t tick = 1U;
};
CaptureTask gTaskCal;
CaptureTask gTaskT;
CaptureTask gTaskMt;
void captureStep(CaptureTask& k) {
  for (std::uint32_t i = 1U; i <= kCalEdgesPerSample; ++i) {
    ++k.seq;
    k.ring.ISR_push(k.seq, k.tickTime + i * (kCalPeriodTicks / kCalEdgesPerSample) - 7U);
  }
  k.tickTime += kCalPeriodTicks;
  ++k.tick;
  gSink = k.task.sampleWithCapture(TickSample{k.tick, k.seq, true}, TickSample{k.tick, k.tickTime, true}).status;
}
__attribute__((noinline)) void callTaskCal() { captureStep(gTaskCal); }
__attribute__((noinline)) void callTaskT() { captureStep(gTaskT); }
__attribute__((noinline)) void callTaskMt() { captureStep(gTaskMt); }
bool configureCapture(CaptureTask& k, rwtacho::core::EstimatorKind kind, std::uint16_t window, std::uint32_t pulses) {
  rwtacho::core::TachoConfig c = rwtacho::core::defaultConfig();
  c.windowSamples = window;
  c.pulsesPerRev = pulses;
  c.thetaEMilliDeg = 180'000U / pulses - 1U < 1'000U ? 180'000U / pulses - 1U : 1'000U;  // e < 1 spacing
  c.estimator = kind;
  k.task.attachCapture(&k.path);
  if (k.task.configure(c) != rwtacho::core::ConfigError::Ok) {
    return false;
  }
  k.task.sampleWithCapture(TickSample{k.tick, k.seq, true}, TickSample{k.tick, k.tickTime, true});
  return true;
}
bool captureHealthy(const CaptureTask& k) {
  const std::uint32_t s = k.task.telemetry().status;
  const std::uint32_t bad = rwtacho::core::status::kBandLow | rwtacho::core::status::kBandHigh |
                            rwtacho::core::status::kPulseMissing | rwtacho::core::status::kPulseSpurious;
  return (s & bad) == 0U && (s & rwtacho::core::status::kCaptureEstimate) != 0U &&
         k.task.telemetry().missingPulses == 0U && k.task.telemetry().spuriousEdges == 0U;
}

template <void (*F)()>
void phase(const char* name, std::uint32_t calls) {
  CALLGRIND_ZERO_STATS;
  CALLGRIND_TOGGLE_COLLECT;
  for (std::uint32_t i = 0U; i < calls; ++i) {
    F();
  }
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_DUMP_STATS_AT(name);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s WINDOW [CALLS]\n", argv[0]);
    return 2;
  }
  const auto window = static_cast<std::uint16_t>(std::strtoul(argv[1], nullptr, 10));
  const auto calls = static_cast<std::uint32_t>(argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 1000UL);
  const auto pulses = static_cast<std::uint32_t>(argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 18UL);
  rwtacho::core::TachoConfig c = rwtacho::core::defaultConfig();
  c.windowSamples = window;
  if (gTask.configure(c) != rwtacho::core::ConfigError::Ok) {
    std::fprintf(stderr, "window %u: configuration rejected\n", static_cast<unsigned>(window));
    return 2;
  }
  // steady state: prime, fill the window and more, before measuring
  for (std::uint32_t i = 0U; i < 2U * window + 10U; ++i) {
    callStep();
  }
  gWindow.reset(window);
  for (std::uint32_t i = 0U; i < 2U * window + 10U; ++i) {
    callPush();
  }
  const rwtacho::core::CalibratedConfig cc{
      pulses, 100'000U, 1'000'000U, 32U,   window, rwtacho::model::fixed::misplacementQ16(1'000U, pulses) % 60'000U,
      0U,     131U,     16'384U,    6'554U};
  if (gCal.configure(cc) != rwtacho::core::CalibratedConfigError::Ok) {
    std::fprintf(stderr, "calibrated estimator: configuration rejected (P %u, W %u)\n", pulses,
                 static_cast<unsigned>(window));
    return 2;
  }
  gCal.prime(0U);
  const std::uint32_t warm = (8U * pulses) / kCalEdgesPerSample + 2U * window + 20U;  // learn every pulse, fill
  for (std::uint32_t i = 0U; i < warm; ++i) {
    callCalStep();
  }
  if (!configureCapture(gTaskCal, rwtacho::core::EstimatorKind::Calibrated, window, pulses) ||
      !configureCapture(gTaskT, rwtacho::core::EstimatorKind::TMethod, window, pulses) ||
      !configureCapture(gTaskMt, rwtacho::core::EstimatorKind::MtMethod, window, pulses)) {
    std::fprintf(stderr, "SpeedTask with a capture estimator: configuration rejected (P %u, W %u)\n", pulses,
                 static_cast<unsigned>(window));
    return 2;
  }
  for (std::uint32_t i = 0U; i < warm; ++i) {
    callTaskCal();
    callTaskT();
    callTaskMt();
  }
  phase<callEmpty>("baseline", calls);
  phase<callOnEdge>("isr_on_edge", calls);
  phase<callOnEdgeCaptured>("isr_on_edge_captured", calls);
  phase<callOnTick>("isr_on_tick", calls);
  phase<callStep>("step", calls);
  phase<callPush>("window_push", calls);
  phase<callCalStep>("cal_step", calls);
  phase<callTaskCal>("task_cal", calls);
  phase<callTaskT>("task_t", calls);
  phase<callTaskMt>("task_mt", calls);
  const std::uint32_t s = gTask.telemetry().status;
  const bool flagged = (s & (rwtacho::core::status::kBandLow | rwtacho::core::status::kBandHigh)) != 0U;
  const bool full = (s & rwtacho::core::status::kWindowFull) != 0U;
  const bool learned = gCal.positions().allConverged() && gCal.full() && gCal.health().faults == 0U;
  const bool tasksOk =
      captureHealthy(gTaskCal) && captureHealthy(gTaskT) && captureHealthy(gTaskMt) && gTaskCal.path.patternLearned();
  std::printf("window %u, P %u: steady state %s, %s, calibrated %s, capture tasks %s\n", static_cast<unsigned>(window),
              pulses, full ? "window full" : "NOT FULL", flagged ? "FLAGGED" : "healthy",
              learned ? "learned" : "NOT LEARNED", tasksOk ? "healthy and learned" : "NOT STEADY");
  return (full && !flagged && learned && tasksOk) ? 0 : 1;
}
