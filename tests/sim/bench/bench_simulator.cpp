// Simulator benchmarks (docs/simulator.md, "Performance").
//
//   BM_CountLogFastPath/P/rpm      a day of 10 Hz samples (864000) at constant speed with
//                                  nonuniformity: the O(log P)-per-sample fast path. Per-sample
//                                  time must not depend on the speed (60 vs 6000 vs 10000 rpm).
//   BM_CountLogEdgePath/P/rpm      the same log through the edge path (forceEdgePath), for
//                                  comparison: its cost grows with the number of edges.
//   BM_EdgeStreamConstantSpeed/P/rpm  EdgeStream::emitUntil at constant speed with nonuniformity,
//                                  one call per sample as SimulatedBench makes them; edges/s.
//   BM_EdgeStreamWithEffects       the same with missed pulses, spurious pulses and edge jitter.
//   BM_EdgeStreamRamp              edges of an accelerating wheel (closed-form inversion).
#include <benchmark/benchmark.h>
#include <map>
#include <string>

#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace {

using rwtacho::effects::findEffect;
using rwtacho::effects::Params;
using rwtacho::sim::EffectInstance;
using rwtacho::sim::SimRequest;

constexpr std::size_t kDayOf10HzSamples = 864'000;

EffectInstance effect(const std::string& name, std::map<std::string, std::string> kv) {
  return EffectInstance{findEffect(name), Params(std::move(kv))};
}

SimRequest wheel(int pulses, double rpm, std::size_t samples) {
  SimRequest r;
  r.setup.pulsesPerRev = pulses;
  r.setup.tsSec = 0.1;
  r.setup.rpm = rpm;
  r.setup.phaseDeg = 3.0;
  r.setup.seed = 7;
  r.setup.samples = samples;
  r.effects.push_back(effect("nonuniformity", {{"theta_e", "1"}}));
  return r;
}

void BM_CountLogFastPath(benchmark::State& state) {
  const SimRequest req =
      wheel(static_cast<int>(state.range(0)), static_cast<double>(state.range(1)), kDayOf10HzSamples);
  for (auto _ : state) {
    rwtacho::sim::SimResult res;
    const std::string err = rwtacho::sim::simulate(req, res);
    if (!err.empty() || !res.fastPath) {
      state.SkipWithError("fast path not taken");
      return;
    }
    benchmark::DoNotOptimize(res.counts.data());
  }
  state.counters["s_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(kDayOf10HzSamples),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kDayOf10HzSamples));
}
BENCHMARK(BM_CountLogFastPath)
    ->Args({18, 60})
    ->Args({18, 6000})
    ->Args({18, 10000})  // a day at 10000 rpm is the edge of the exact angle range (5.2e9 deg)
    ->Args({64, 6000})
    ->Unit(benchmark::kMillisecond);

void BM_CountLogEdgePath(benchmark::State& state) {
  const std::size_t samples = 86'400;  // a tenth of the fast path's log: the edge path is O(edges)
  SimRequest req = wheel(static_cast<int>(state.range(0)), static_cast<double>(state.range(1)), samples);
  req.forceEdgePath = true;
  std::uint64_t edges = 0;
  for (auto _ : state) {
    rwtacho::sim::SimResult res;
    (void)rwtacho::sim::simulate(req, res);
    edges += res.edges;
    benchmark::DoNotOptimize(res.counts.data());
  }
  state.counters["edges_per_s"] = benchmark::Counter(static_cast<double>(edges), benchmark::Counter::kIsRate);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * samples));
}
BENCHMARK(BM_CountLogEdgePath)->Args({18, 60})->Args({18, 6000})->Unit(benchmark::kMillisecond);

void runEdgeStream(benchmark::State& state, const SimRequest& req) {
  rwtacho::sim::RunPlan plan;
  if (!rwtacho::sim::plan(req, plan).empty()) {
    state.SkipWithError("plan failed");
    return;
  }
  std::uint64_t edges = 0;
  for (auto _ : state) {
    rwtacho::sim::EdgeStream stream(req, plan);
    std::uint64_t n = 0;
    for (std::size_t i = 1; i < plan.sampleTimes.size(); ++i) {
      stream.emitUntil(plan.sampleTimes[i], [&n](const rwtacho::effects::Edge& e) {
        benchmark::DoNotOptimize(e.tSec);
        ++n;
      });
    }
    edges += n;
  }
  state.counters["edges_per_s"] = benchmark::Counter(static_cast<double>(edges), benchmark::Counter::kIsRate);
  state.SetItemsProcessed(static_cast<std::int64_t>(edges));
}

void BM_EdgeStreamConstantSpeed(benchmark::State& state) {
  runEdgeStream(state, wheel(static_cast<int>(state.range(0)), static_cast<double>(state.range(1)), 10'000));
}
BENCHMARK(BM_EdgeStreamConstantSpeed)
    ->Args({18, 6000})
    ->Args({64, 6000})
    ->Args({18, 60000})
    ->Unit(benchmark::kMillisecond);

void BM_EdgeStreamWithEffects(benchmark::State& state) {
  SimRequest req = wheel(18, 6000, 10'000);
  req.effects.push_back(effect("missed_pulses", {{"p", "0.01"}}));
  req.effects.push_back(effect("spurious_pulses", {{"rate", "10"}}));
  req.effects.push_back(effect("edge_jitter", {{"sigma", "1e-6"}}));
  runEdgeStream(state, req);
}
BENCHMARK(BM_EdgeStreamWithEffects)->Unit(benchmark::kMillisecond);

void BM_EdgeStreamRamp(benchmark::State& state) {
  SimRequest req = wheel(18, 3000, 10'000);
  req.effects.push_back(effect("acceleration", {{"rate", "2"}}));
  runEdgeStream(state, req);
}
BENCHMARK(BM_EdgeStreamRamp)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
