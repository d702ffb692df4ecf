// Callgrind driver: instructions per ISR call and per sampling step, for one window length.
//
// Usage (under valgrind, see run_callgrind.py):
//   valgrind --tool=callgrind --collect-atstart=no callgrind_driver WINDOW [CALLS]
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
  phase<callEmpty>("baseline", calls);
  phase<callOnEdge>("isr_on_edge", calls);
  phase<callOnEdgeCaptured>("isr_on_edge_captured", calls);
  phase<callOnTick>("isr_on_tick", calls);
  phase<callStep>("step", calls);
  phase<callPush>("window_push", calls);
  const std::uint32_t s = gTask.telemetry().status;
  const bool flagged = (s & (rwtacho::core::status::kBandLow | rwtacho::core::status::kBandHigh)) != 0U;
  const bool full = (s & rwtacho::core::status::kWindowFull) != 0U;
  std::printf("window %u: steady state %s, %s\n", static_cast<unsigned>(window), full ? "window full" : "NOT FULL",
              flagged ? "FLAGGED" : "healthy");
  return (full && !flagged) ? 0 : 1;
}
