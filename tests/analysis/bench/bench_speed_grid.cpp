// Analysis benchmark across the operating range (issue 13): `rwtacho analyze LOG --diagnose` on
// count logs written by an independent generator (tests/analysis/speed_logs.py --grid DIR: every
// effect it can write, 10..6000 rpm, P 18 and 36, 20 000 samples by default). One benchmark per log
// file; the timed region is analysis::analyze after the file is read. The label is the effect the
// diagnosis named, so a speed-up that changes the answer shows. Figures and the command:
// docs/analysis.md, "Speed".
//
// usage: analysis_grid_bench DIR [benchmark flags]   (DIR: the logs; RWTACHO_THREADS as the CLI)
#include <algorithm>
#include <benchmark/benchmark.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/log_observations.hpp"
#include "rwtacho/io/count_log.hpp"

namespace an = rwtacho::analysis;
namespace io = rwtacho::io;

namespace {

bool toObservations(const std::string& path, an::Observations& o) {
  io::CountLog log;
  std::string err = io::readCountLog(path, log);
  if (err.empty()) {
    err = an::observationsFromLog(log, o);
  }
  if (!err.empty()) {
    std::fprintf(stderr, "analysis_grid_bench: %s: %s\n", path.c_str(), err.c_str());
    return false;
  }
  return true;
}

void runOne(benchmark::State& state, const an::Observations& obs) {
  std::string named;
  for (auto _ : state) {
    an::AnalyzeOptions opt;
    opt.diagnose = true;
    if (const char* t = std::getenv("RWTACHO_THREADS")) {
      opt.threads = static_cast<unsigned>(std::max(1, std::atoi(t)));
    }
    an::AnalysisResult r;
    if (!an::analyze(obs, opt, r).empty()) {
      state.SkipWithError("analyze failed");
      return;
    }
    named = r.missingEffect.empty() ? "(none)" : r.missingEffect;
    for (std::size_t i = 1; i < r.steps.size(); ++i) {
      if (!r.steps[i].added.empty()) {
        named += "+" + r.steps[i].added;
      }
    }
    benchmark::DoNotOptimize(r.final.meanNll);
  }
  state.SetLabel(named);
  state.counters["samples"] = static_cast<double>(obs.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') {
    std::fprintf(stderr,
                 "usage: analysis_grid_bench DIR [benchmark flags]\n"
                 "  DIR: count logs from tests/analysis/speed_logs.py DIR --grid\n");
    return 2;
  }
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(argv[1], ec)) {
    if (e.path().extension() == ".csv") {
      files.push_back(e.path().string());
    }
  }
  if (ec || files.empty()) {
    std::fprintf(stderr, "analysis_grid_bench: no .csv logs in %s\n", argv[1]);
    return 2;
  }
  std::sort(files.begin(), files.end());
  static std::vector<an::Observations> logs;
  logs.reserve(files.size());
  for (const std::string& f : files) {
    an::Observations o;
    if (!toObservations(f, o)) {
      return 2;
    }
    logs.push_back(std::move(o));
    const an::Observations* p = &logs.back();
    benchmark::RegisterBenchmark(std::filesystem::path(f).stem().string().c_str(),
                                 [p](benchmark::State& s) { runOne(s, *p); })
        ->Iterations(1)
        ->Unit(benchmark::kSecond)
        ->UseRealTime()
        ->MeasureProcessCPUTime();
  }
  argv[1] = argv[0];
  int n = argc - 1;
  benchmark::Initialize(&n, argv + 1);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
