// Analysis benchmark (Google Benchmark): compare + diagnose on long logs, the speed goal of
// issue 4 (1 million samples within 10 s on the 2-core development machine). The log is
// simulated outside the timed region; the timed region is analysis::analyze with --diagnose,
// i.e. what `rwtacho analyze LOG --diagnose` does after reading the file. Figures and the exact
// command: docs/analysis.md, "Speed".
#include <benchmark/benchmark.h>
#include <cstdio>
#include <string>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;
namespace sim = rwtacho::sim;

namespace {

an::Observations makeLog(std::size_t samples, bool withRef) {
  sim::SimRequest req;
  req.setup.pulsesPerRev = 18;
  req.setup.tsSec = 0.1;
  req.setup.rpm = 47.0;
  req.setup.samples = samples;
  req.setup.seed = 7;
  req.setup.phaseDeg = 3.0;
  std::string err;
  auto spec = fx::parseEffectSpec("nonuniformity:theta_e=1", err);
  const fx::Effect* e = nullptr;
  fx::resolve(*spec, e);
  req.effects.push_back(sim::EffectInstance{e, spec->params});
  sim::SimResult r;
  if (!sim::simulate(req, r).empty()) {
    std::abort();
  }
  an::Observations o;
  o.pulsesPerRev = 18;
  o.tsSec = 0.1;
  o.t = r.tNominal;
  o.counts = r.counts;
  if (withRef) {
    o.refRpm = r.refRpm;
  }
  return o;
}

// args: samples, with ref_rpm (1) or not (0)
void BM_CompareAndDiagnose(benchmark::State& state) {
  const an::Observations obs = makeLog(static_cast<std::size_t>(state.range(0)), state.range(1) != 0);
  std::string named;
  for (auto _ : state) {
    an::AnalyzeOptions opt;
    opt.diagnose = true;
    an::AnalysisResult r;
    if (!an::analyze(obs, opt, r).empty()) {
      state.SkipWithError("analyze failed");
      return;
    }
    named = r.missingEffect;
    benchmark::DoNotOptimize(r.final.meanNll);
  }
  if (named != "nonuniformity") {
    state.SkipWithError(("named " + named + ", not nonuniformity").c_str());
  }
  state.counters["samples"] = static_cast<double>(state.range(0));
}

}  // namespace

BENCHMARK(BM_CompareAndDiagnose)
    ->Args({1000000, 1})
    ->Args({1000000, 0})
    ->Args({100000, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

BENCHMARK_MAIN();
