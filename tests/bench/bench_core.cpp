// Google Benchmark of the flight core's hot paths (ns/op on this host, reported only; the
// deterministic, asserted figures are the callgrind instruction counts, run_callgrind.py).
#include <benchmark/benchmark.h>
#include <cstdint>

#include "rwtacho/core/moving_average.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"

namespace {

using rwtacho::core::PulseCounter;
using rwtacho::core::SpeedTask;
using rwtacho::core::TickLatch;
using rwtacho::core::TickSample;

void BM_IsrOnEdge(benchmark::State& state) {
  PulseCounter<> counter;
  for (auto _ : state) {
    counter.ISR_onEdge();
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(counter.total());
}
BENCHMARK(BM_IsrOnEdge);

void BM_IsrOnEdgeCaptured(benchmark::State& state) {
  PulseCounter<> counter;
  std::uint32_t t = 0U;
  for (auto _ : state) {
    counter.ISR_onEdgeCaptured(t++);
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(counter.lastCapture());
}
BENCHMARK(BM_IsrOnEdgeCaptured);

void BM_IsrOnTick(benchmark::State& state) {
  TickLatch<> latch;
  std::uint32_t raw = 0U;
  for (auto _ : state) {
    latch.ISR_onTick(raw += 30U);
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(latch.read());
}
BENCHMARK(BM_IsrOnTick);

void BM_SpeedTaskStep(benchmark::State& state) {
  rwtacho::core::TachoConfig c = rwtacho::core::defaultConfig();
  c.windowSamples = static_cast<std::uint16_t>(state.range(0));
  SpeedTask<> task;
  (void)task.configure(c);
  std::uint32_t seq = 0U;
  std::uint32_t raw = 0U;
  for (int i = 0; i < 200; ++i) {  // fill the window: steady state
    raw += 30U + static_cast<std::uint32_t>(i & 1);
    (void)task.step(TickSample{++seq, raw, true});
  }
  for (auto _ : state) {
    raw += 30U + (seq & 1U);
    benchmark::DoNotOptimize(task.step(TickSample{++seq, raw, true}));
  }
}
BENCHMARK(BM_SpeedTaskStep)->Arg(1)->Arg(18)->Arg(128);

void BM_MovingWindowPush(benchmark::State& state) {
  rwtacho::core::MovingWindow<128> w;
  w.reset(static_cast<std::uint16_t>(state.range(0)));
  std::uint32_t c = 0U;
  for (auto _ : state) {
    w.push(c++ & 63U, 1U);
    benchmark::DoNotOptimize(w.sumCounts());
  }
}
BENCHMARK(BM_MovingWindowPush)->Arg(1)->Arg(18)->Arg(128);

}  // namespace

BENCHMARK_MAIN();
