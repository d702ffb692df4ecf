// Instruction count of one sampling step on a bare-metal target (the ctest
// bench_step_instructions and tests/bench/target/count_step.sh run it under qemu-system-arm).
// The task is configured (default configuration, window from the build define
// STEP_COST_WINDOW), its window is filled with a healthy wheel's counts, then one more step runs
// between measureBegin() and measureEnd(): count_instructions.sh counts the instructions
// executed from the first to the second.
#include <cstdint>

#include "markers.hpp"
#include "rwtacho/core/speed_task.hpp"

#ifndef STEP_COST_WINDOW
#define STEP_COST_WINDOW 18
#endif

namespace {
rwtacho::core::SpeedTask<> gTask;
volatile std::uint32_t gSink;
}  // namespace

int main() {
  rwtacho::core::TachoConfig c = rwtacho::core::defaultConfig();
  c.windowSamples = STEP_COST_WINDOW;
  if (gTask.configure(c) != rwtacho::core::ConfigError::Ok) {
    return 2;
  }
  std::uint32_t raw = 0U;
  std::uint32_t seq = 1U;
  (void)gTask.step(rwtacho::core::TickSample{seq, raw, true});
  for (std::uint32_t n = 0U; n < 3U * STEP_COST_WINDOW + 8U; ++n) {  // 50 rpm at P 18, Ts 0.1 s: 1 or 2 counts
    ++seq;
    raw += (n % 2U == 0U) ? 1U : 2U;
    gSink = gTask.step(rwtacho::core::TickSample{seq, raw, true}).count;
  }
  ++seq;
  raw += 1U;
  const rwtacho::core::TickSample s{seq, raw, true};
  measureBegin();
  gSink = gTask.step(s).count;
#ifdef STEP_COST_INJECT_WINDOW_LOOP
  // the gate's negative test (bench_step_growth_bites): a per-entry pass over the window
  for (std::uint32_t i = 0U; i < STEP_COST_WINDOW; ++i) {
    gSink = i;
  }
#endif
  measureEnd();
  return 0;
}
