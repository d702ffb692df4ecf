// rwtacho demo: the whole loop on the embedded default configuration.
//   1. a simulated wheel (the paper's Table 1 wheel: P = 18, Ts = 0.1 s) on a slow speed ramp,
//      with a hidden effect (pulse misplacement, theta_e = 1 deg, unknown to the analysis);
//   2. the flight core counts it: simulated edges drive its ISR entry through the HAL in
//      simulated time, with the embedded default configuration (core::defaultConfig());
//   3. the analysis compares the paper's model with the flight core's log, locates the failure,
//      names the missing effect, adds it and shows the error falling, with plots.
#include <cmath>
#include <cstdio>
#include <sys/stat.h>

#include "args.hpp"
#include "commands.hpp"
#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/html_report.hpp"
#include "rwtacho/analysis/log_observations.hpp"
#include "rwtacho/analysis/report.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/io/count_log.hpp"
#include "rwtacho/sim/simulator.hpp"
#include "sim_truth.hpp"

namespace rwtacho::cli {

int cmdDemo(int argc, char** argv) {
  std::optional<std::string> outDir;
  std::optional<std::int64_t> seed;
  bool noPlots = false;
  ArgParser ap("demo", "[--out DIR] [--seed N] [--no-plots]",
               "Runs the whole loop on the embedded default configuration: a simulated wheel with a hidden\n"
               "effect, the flight core counting it through the HAL, the analysis naming the effect and the\n"
               "error falling. Writes DIR/wheel.csv, DIR/analysis.json, DIR/report.html and DIR/plots/*.png.");
  ap.text("--out", "DIR", "output directory (default out/demo)", outDir);
  ap.integer("--seed", "N", "seed of the hidden misplacement pattern (default 7)", seed);
  ap.flag("--no-plots", "skip the plots", noPlots);
  switch (ap.parse(argc, argv, 2)) {
    case ArgParser::Result::Help: std::fputs(ap.message().c_str(), stdout); return 0;
    case ArgParser::Result::Error: return usageError("demo", ap.message());
    case ArgParser::Result::Ok: break;
  }
  const std::string dir = outDir.value_or("out/demo");
  ::mkdir("out", 0755);
  ::mkdir(dir.c_str(), 0755);

  const core::TachoConfig def = core::defaultConfig();
  SimOptions o;
  o.pulsesPerRev = def.pulsesPerRev;
  o.tsSec = def.samplePeriodUs * 1e-6;
  o.rpm = 100.0;
  o.samples = 3000;  // 300 s
  o.seed = static_cast<std::uint64_t>(seed.value_or(7));
  o.phaseDeg = 3.0;
  o.thetaE = def.thetaEMilliDeg / 1000.0;  // the hidden effect
  o.effects = {"acceleration:rate=0.2"};   // 100 -> 160 rpm: the ramp is in ref_rpm, not hidden
  o.window = def.windowSamples;
  o.monitorThetaE = def.thetaEMilliDeg / 1000.0;

  std::printf("rwtacho demo (embedded default configuration: P = %u, Ts = %u us, window %u, theta_e %u mdeg)\n\n",
              def.pulsesPerRev, def.samplePeriodUs, def.windowSamples, def.thetaEMilliDeg);
  std::printf("1. wheel: %zu samples (%.0f s), speed ramp 100 -> 160 rpm (in ref_rpm)\n", o.samples,
              o.samples * o.tsSec);
  std::printf("   hidden effect: the tacho pulses are misplaced by up to %.1f deg (random pattern, seed %llu)\n",
              *o.thetaE, static_cast<unsigned long long>(o.seed));

  sim::SimRequest req;
  std::string err = buildSimRequest(o, req);
  if (!err.empty()) {
    return usageError("demo", err);
  }
  sim::SimResult res;
  err = sim::simulate(req, res);
  if (!err.empty()) {
    return usageError("demo", err);
  }
  std::vector<core::TachoTelemetry> tel;
  core::TachoConfig cfg{};
  err = runFlightCore(req, o, tel, cfg);
  if (!err.empty()) {
    return usageError("demo", err);
  }
  std::size_t same = 0;
  std::size_t flagged = 0;
  std::size_t checked = 0;
  double worstAvgErr = 0.0;
  for (std::size_t i = 0; i < tel.size(); ++i) {
    same += static_cast<std::int64_t>(tel[i].count) == res.counts[i] ? 1U : 0U;
    if ((tel[i].status & core::status::kBandChecked) != 0U) {
      ++checked;
      flagged += (tel[i].status & (core::status::kBandLow | core::status::kBandHigh)) != 0U ? 1U : 0U;
    }
    if ((tel[i].status & core::status::kWindowFull) != 0U) {
      worstAvgErr = std::max(worstAvgErr, std::fabs(tel[i].avgSpeedRpmQ16 / 65536.0 - res.refRpm[i]));
    }
  }
  std::printf("\n2. flight core (fixed point, through the simulated HAL): %zu samples counted\n", tel.size());
  std::printf("   counts equal to the simulator's: %zu of %zu\n", same, tel.size());
  std::printf("   error-bound monitor: %zu of %zu checked samples outside its band (a healthy wheel: 0)\n", flagged,
              checked);
  std::printf("   moving-average speed (window %u) vs true speed: worst |error| %.3f rpm\n", cfg.windowSamples,
              worstAvgErr);

  io::CountLog log;
  log.pulsesPerRev = o.pulsesPerRev;
  log.tsSec = o.tsSec;
  log.t = res.tNominal;
  log.refRpm = res.refRpm;
  log.count.resize(tel.size());
  for (std::size_t i = 0; i < tel.size(); ++i) {
    log.count[i] = tel[i].count;
  }
  log.metadata["counted_by"] = "rwtacho flight core, embedded default configuration";
  const std::string logPath = dir + "/wheel.csv";
  err = io::writeCountLog(logPath, log);
  if (!err.empty()) {
    return usageError("demo", err);
  }
  std::printf("   log: %s\n\n3. analysis (rwtacho analyze %s --diagnose --json %s/analysis.json --plots %s/plots)\n\n",
              logPath.c_str(), logPath.c_str(), dir.c_str(), dir.c_str());

  const analysis::Observations obs = analysis::observationsFromLog(log, static_cast<int>(o.pulsesPerRev), o.tsSec);
  analysis::AnalyzeOptions aopt;
  aopt.diagnose = true;
  analysis::AnalysisResult ar;
  err = analysis::analyze(obs, aopt, ar);
  if (!err.empty()) {
    return usageError("demo", err);
  }
  std::fputs(analysis::textReport(ar, logPath).c_str(), stdout);
  err = analysis::writeJson(ar, logPath, dir + "/analysis.json");
  if (!err.empty()) {
    return usageError("demo", err);
  }
  // the demo knows the hidden effect: its report shows the true parameters beside the fitted ones
  err = analysis::writeHtmlReport(ar, logPath, simulationTruth(req, res), dir + "/report.html");
  if (!err.empty()) {
    return usageError("demo", err);
  }
  std::printf("\nreport: %s/report.html (open it in a browser)\n", dir.c_str());
  int rc = 0;
  if (!noPlots) {
    std::vector<std::string> written;
    err = analysis::writePlots(ar, dir + "/plots", written);
    if (!err.empty()) {
      std::fprintf(stderr, "rwtacho demo: error: %s\n", err.c_str());
      rc = 1;
    } else {
      std::printf("\nplots: %zu PNG files in %s/plots\n", written.size(), dir.c_str());
    }
  }
  const bool named = ar.missingEffect == "nonuniformity";
  std::printf("\ndemo result: the analysis %s the hidden effect (%s)%s\n", named ? "named" : "did NOT name",
              ar.missingEffect.empty() ? "none" : ar.missingEffect.c_str(),
              named ? "" : " -- this is a failure of the analysis");
  return named ? rc : 1;
}

}  // namespace rwtacho::cli
