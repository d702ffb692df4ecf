// rwtacho simulate: the wheel stand-in. Writes a count log in the CSV contract
// (include/rwtacho/io/count_log.hpp), optionally the edge timestamps, optionally with the flight
// core counting the simulated edges through the HAL (--flight-core).
//
// Nothing already recorded is lost: --out and --edges are written to temporary files beside
// their targets and renamed over them only when the whole run has succeeded.
// Exit status: 0 done; 1 the files could not be written (or out of memory); 2 a bad option or
// value (one line on stderr naming it).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <new>
#include <sys/stat.h>
#include <unistd.h>

#include "args.hpp"
#include "commands.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/io/atomic_file.hpp"
#include "rwtacho/io/count_log.hpp"
#include "rwtacho/io/numbers.hpp"
#include "rwtacho/sim/flight_node.hpp"
#include "rwtacho/sim/simulator.hpp"
#include "sim_truth.hpp"

namespace rwtacho::cli {

namespace {

/// The --edges file: "t,pulse", one line per final edge in (tau_0, tau_N]. Times are written in
/// the shortest form that reads back as the same double, so a reader binning them into
/// (t - Ts, t] finds exactly the logged counts, ties included.
class EdgeFileWriter final : public sim::EdgeObserver {
 public:
  explicit EdgeFileWriter(std::FILE* f) : f_(f) { std::fputs("t,pulse\n", f_); }
  void onEdge(const effects::Edge& e) override {
    if (started_) {
      char buf[64];
      const auto r = std::to_chars(buf, buf + sizeof buf, e.tSec);
      *r.ptr = '\0';
      std::fprintf(f_, "%s,%d\n", buf, e.pulse);
    }
  }
  void onTick(std::size_t n, double) override { started_ = started_ || n == 0; }

 private:
  std::FILE* f_;
  bool started_ = false;
};

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {};
  struct stat sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int ioError(const std::string& message) {
  std::fprintf(stderr, "rwtacho simulate: error: %s\n", message.c_str());
  return 1;
}

int runSimulate(int argc, char** argv);

}  // namespace

std::string buildSimRequest(const SimOptions& o, sim::SimRequest& req) {
  req = sim::SimRequest{};
  req.setup.pulsesPerRev = static_cast<int>(o.pulsesPerRev);
  req.setup.tsSec = o.tsSec;
  req.setup.rpm = o.rpm;
  req.setup.phaseDeg = o.phaseDeg;
  req.setup.seed = o.seed;
  req.setup.samples = o.samples;
  if (o.thetaE && !o.offsets.empty()) {
    return "give either --theta-e (random offsets from --seed) or --offsets, not both";
  }
  std::vector<effects::EffectSpec> specs;
  if (o.thetaE || !o.offsets.empty()) {
    effects::EffectSpec s{"nonuniformity", {}};
    if (o.thetaE) {
      s.params.setReal("theta_e", *o.thetaE);
    } else {
      std::vector<double> v;
      if (!io::parseRealList(o.offsets, ',', v)) {
        return "--offsets: '" + o.offsets + "' is not a comma-separated list of numbers (degrees)";
      }
      // the shortest text that reads back as the same double: the simulator gets exactly the
      // offsets given (formatReal's 10 digits would round them)
      std::string joined;
      for (double x : v) {
        char buf[64];
        const auto r = std::to_chars(buf, buf + sizeof buf, x);
        joined += (joined.empty() ? "" : ";") + std::string(buf, r.ptr);
      }
      s.params.set("offsets", joined);
    }
    specs.push_back(s);
  }
  if (o.profile) {
    effects::EffectSpec s{"acceleration", {}};
    s.params.set("profile", *o.profile);
    specs.push_back(s);
  }
  for (const std::string& text : o.effects) {
    std::string err;
    auto spec = effects::parseEffectSpec(text, err);
    if (!spec) {
      return err;
    }
    specs.push_back(*spec);
  }
  for (const effects::EffectSpec& s : specs) {
    const effects::Effect* e = nullptr;
    const std::string err = effects::resolve(s, e);
    if (!err.empty()) {
      return err;
    }
    req.effects.push_back(sim::EffectInstance{e, s.params});
  }
  return "";
}

std::string runFlightCore(const sim::SimRequest& req, const SimOptions& o, std::vector<core::TachoTelemetry>& tel,
                          core::TachoConfig& cfgOut) {
  const double tsUs = req.setup.tsSec * 1e6;
  if (std::fabs(tsUs - std::round(tsUs)) > 1e-6) {
    return "--flight-core needs --ts in whole microseconds (got " + io::formatReal(req.setup.tsSec) + " s)";
  }
  sim::SimulatedBench bench(req);
  if (!bench.error().empty()) {
    return bench.error();
  }
  core::TachoConfig cfg = core::defaultConfig();
  cfg.pulsesPerRev = static_cast<std::uint32_t>(req.setup.pulsesPerRev);
  cfg.samplePeriodUs = static_cast<std::uint32_t>(std::llround(tsUs));
  cfg.windowSamples = static_cast<std::uint16_t>(o.window);
  cfg.thetaEMilliDeg = static_cast<std::uint32_t>(std::llround(o.monitorThetaE * 1000.0));
  cfg.tachoModel = o.monitorThetaE > 0.0 ? core::TachoModel::Nonuniform : core::TachoModel::Ideal;
  const double maxRpm = std::min(32767.0, std::fabs(req.setup.rpm) * 1.5 + 1000.0);
  cfg.maxRpm = static_cast<std::uint32_t>(maxRpm);
  cfg.counterWidthBits = static_cast<std::uint8_t>(std::max(8U, bench.plan().counterBits));
  cfgOut = cfg;
  sim::FlightNode node(cfg);
  if (node.configError() != core::ConfigError::Ok) {
    return std::string("flight core configuration rejected: ") + core::configErrorName(node.configError());
  }
  bench.attachEdgeHook(node.edgeHook());
  if (node.attachTick(bench.samplingTick()) != hal::HalStatus::Ok || bench.edgeInput().start() != hal::HalStatus::Ok ||
      bench.samplingTick().start(cfg.samplePeriodUs) != hal::HalStatus::Ok) {
    return "simulated bench did not start";
  }
  tel.clear();
  tel.reserve(req.setup.samples);
  (void)node.run(bench.samplingTick(), req.setup.samples + 1, 0U, [&](const core::TachoTelemetry& t) {
    if ((t.status & core::status::kCountValid) != 0U) {
      tel.push_back(t);
    }
  });
  if (tel.size() != req.setup.samples) {
    return "flight core produced " + std::to_string(tel.size()) + " samples, expected " +
           std::to_string(req.setup.samples);
  }
  return "";
}

int cmdSimulate(int argc, char** argv) {
  try {
    return runSimulate(argc, argv);
  } catch (const std::bad_alloc&) {
    // the only exception the library forces on this path: a run too large for this machine
    return ioError("out of memory (use fewer --samples)");
  }
}

namespace {

int runSimulate(int argc, char** argv) {
  SimOptions o;
  std::optional<std::int64_t> pulses, samples, seed, window;
  std::optional<double> ts, rpm, phase, thetaE, monitorThetaE;
  std::optional<std::string> offsets, out, edges, profile;
  bool noRef = false, flightCore = false, progress = false, quiet = false, truth = false;
  ArgParser ap("simulate",
               "--rpm RPM --samples N --out LOG.csv [--pulses-per-rev P] [--ts S] [--phase DEG]\n"
               "       [--theta-e DEG --seed N | --offsets d0,d1,...] [--effect NAME:key=value,...]...",
               "Simulates a reaction wheel's tacho and the OBC's pulse counting, exactly (edge times by\n"
               "inverting the wheel trajectory, no time stepping), and writes a count log:\n"
               "  # pulses_per_rev: P\n  # ts: S\n  t,count,ref_rpm\n"
               "t is the nominal sample time (s), count the pulses in (t-Ts, t], ref_rpm the true speed.\n"
               "An existing LOG.csv (or EDGES.csv) is replaced only when the run succeeds.\n"
               "Exit status: 0 done, 1 the files could not be written, 2 a bad option or value.");
  ap.integer("--pulses-per-rev", "P", "tacho pulses per revolution, 1..1024 (default 18)", pulses);
  ap.real("--ts", "S", "sampling period in seconds, > 0 (default 0.1)", ts);
  ap.real("--rpm", "RPM", "wheel speed (initial speed with acceleration), rpm; negative: reverse", rpm);
  ap.integer("--samples", "N", "number of samples to log", samples);
  ap.real("--phase", "DEG", "wheel angle at t = 0, degrees (default 0)", phase);
  ap.real("--theta-e", "DEG", "nonuniformity: pulses misplaced uniformly within +-DEG (seeded by --seed)", thetaE);
  ap.integer("--seed", "N", "seed of every random draw of the run (default 1); same seed, same log", seed);
  ap.text("--offsets", "d0,d1,...", "nonuniformity: the P pulse offsets in degrees", offsets);
  ap.repeated("--effect", "NAME[:key=value,...]", "add a physical effect (list below)", o.effects);
  ap.text("--profile", "FILE", "speed profile CSV t,rpm (same as --effect acceleration:profile=FILE)", profile);
  ap.text("--out", "LOG.csv", "count log to write", out);
  ap.text("--edges", "EDGES.csv", "also write every tacho edge: t (s), pulse index (-1: spurious)", edges);
  ap.flag("--no-ref", "leave out the ref_rpm column (as a real wheel log would)", noRef);
  ap.flag("--record-truth",
          "write the true effect parameters into the header ('# true_EFFECT: key=value,...'), which "
          "analyze --report shows beside the fitted ones",
          truth);
  ap.flag("--flight-core",
          "count with the flight core: simulated edges drive its ISR entry through the HAL in simulated time;\n"
          "      adds columns sim_count, core_avg_rpm, core_band_lo, core_band_hi, core_status",
          flightCore);
  ap.integer("--window", "N", "flight core moving-average window (default 18)", window);
  ap.real("--monitor-theta-e", "DEG", "theta_e the flight core's monitor allows (default 1; 0: ideal tacho)",
          monitorThetaE);
  ap.flag("--progress", "always show progress on stderr (default: on a terminal, for long runs)", progress);
  ap.flag("--quiet", "never show progress", quiet);
  ap.epilog("effects (--effect NAME:key=value,...; lists inside a value use ';'):\n" + effects::effectsHelp());
  switch (ap.parse(argc, argv, 2)) {
    case ArgParser::Result::Help: std::fputs(ap.message().c_str(), stdout); return 0;
    case ArgParser::Result::Error: return usageError("simulate", ap.message());
    case ArgParser::Result::Ok: break;
  }
  if (!rpm) {
    return usageError("simulate", "--rpm is required");
  }
  if (!samples) {
    return usageError("simulate", "--samples is required");
  }
  if (!out) {
    return usageError("simulate", "--out is required");
  }
  if (out->empty()) {
    return usageError("simulate", "--out: empty file name");
  }
  if (*samples < 1) {
    return usageError("simulate", "--samples must be at least 1 (got " + std::to_string(*samples) + ")");
  }
  o.pulsesPerRev = pulses.value_or(18);
  // check the range before any narrowing cast (2^32 + 18 must not become 18)
  if (o.pulsesPerRev < 1) {
    return usageError("simulate", "--pulses-per-rev must be at least 1 (got " + std::to_string(o.pulsesPerRev) + ")");
  }
  if (o.pulsesPerRev > static_cast<std::int64_t>(model::kMaxPulses)) {
    return usageError("simulate", "--pulses-per-rev must be at most " + std::to_string(model::kMaxPulses) + " (got " +
                                      std::to_string(o.pulsesPerRev) + ")");
  }
  if (seed && *seed < 0) {
    return usageError("simulate", "--seed must be a non-negative integer (got " + std::to_string(*seed) + ")");
  }
  o.tsSec = ts.value_or(0.1);
  if (!(o.tsSec > 0.0)) {
    return usageError("simulate", "--ts must be > 0 seconds (got " + io::formatReal(o.tsSec) + ")");
  }
  o.rpm = *rpm;
  o.samples = static_cast<std::size_t>(*samples);
  o.phaseDeg = phase.value_or(0.0);
  o.seed = static_cast<std::uint64_t>(seed.value_or(1));
  o.thetaE = thetaE;
  o.offsets = offsets.value_or("");
  o.profile = profile;
  o.window = window.value_or(18);
  o.monitorThetaE = monitorThetaE.value_or(1.0);
  if (o.thetaE && *o.thetaE < 0.0) {
    return usageError("simulate", "--theta-e must be >= 0 degrees");
  }
  if (!(o.monitorThetaE >= 0.0 && o.monitorThetaE < 360.0)) {
    return usageError("simulate",
                      "--monitor-theta-e must be 0..360 degrees (got " + io::formatReal(o.monitorThetaE) + ")");
  }
  if (edges && (edges->empty() || *edges == *out || sameFile(*edges, *out))) {
    return usageError("simulate", "--edges must name a file other than --out");
  }
  if (o.profile && (sameFile(*o.profile, *out) || (edges && sameFile(*o.profile, *edges)))) {
    return usageError("simulate", "--out/--edges would overwrite the --profile input " + *o.profile);
  }
  if (o.window < 1 || o.window > core::cfg::kMaxWindow) {
    return usageError("simulate", "--window must be 1.." + std::to_string(core::cfg::kMaxWindow));
  }

  sim::SimRequest req;
  std::string err = buildSimRequest(o, req);
  if (!err.empty()) {
    return usageError("simulate", err);
  }
  // Plan first: a bad value is reported before any file is touched.
  {
    sim::RunPlan check;
    err = sim::plan(req, check);
    if (!err.empty()) {
      return usageError("simulate", err);
    }
  }
  const bool terminal = isatty(2) != 0;
  const bool showProgress = !quiet && (progress || (terminal && o.samples >= 200000));
  if (showProgress) {
    // Progress goes to stderr only, never into the log: a rewritten line on a terminal, whole
    // lines at most every 10 % elsewhere (a CI log or a file).
    req.progress = [terminal, lastTenth = -1](double f) mutable {
      if (terminal) {
        std::fprintf(stderr, "\rrwtacho simulate: %3.0f%%%s", f * 100.0, f >= 1.0 ? "\n" : "");
      } else if (static_cast<int>(f * 10.0) > lastTenth) {
        lastTenth = static_cast<int>(f * 10.0);
        std::fprintf(stderr, "rwtacho simulate: %3.0f%%\n", f * 100.0);
      }
      std::fflush(stderr);
    };
  }

  // Open both outputs before the (possibly long) run, so an unwritable path fails at once.
  io::AtomicFileWriter outFile(*out);
  if (!outFile.error().empty()) {
    return ioError(outFile.error());
  }
  std::unique_ptr<io::AtomicFileWriter> edgeFile;
  std::unique_ptr<EdgeFileWriter> edgeWriter;
  if (edges) {
    edgeFile = std::make_unique<io::AtomicFileWriter>(*edges);
    if (!edgeFile->error().empty()) {
      return ioError(edgeFile->error());
    }
    edgeWriter = std::make_unique<EdgeFileWriter>(edgeFile->file());
  }
  sim::SimResult res;
  err = sim::simulate(req, res, edgeWriter.get());
  if (!err.empty()) {
    return usageError("simulate", err);
  }

  io::CountLog log;
  log.pulsesPerRev = static_cast<int>(o.pulsesPerRev);
  log.tsSec = o.tsSec;
  log.t = res.tNominal;
  log.count = res.counts;
  if (!noRef) {
    log.refRpm = res.refRpm;
  }
  if (truth) {
    recordTruth(simulationTruth(req, res), log);
  }
  if (flightCore) {
    std::vector<core::TachoTelemetry> tel;
    core::TachoConfig cfg{};
    err = runFlightCore(req, o, tel, cfg);
    if (!err.empty()) {
      return usageError("simulate", err);
    }
    log.extraColumns = {"sim_count", "core_avg_rpm", "core_band_lo", "core_band_hi", "core_status"};
    log.extra.assign(5, std::vector<double>(o.samples));
    for (std::size_t i = 0; i < o.samples; ++i) {
      log.extra[0][i] = static_cast<double>(res.counts[i]);
      log.count[i] = tel[i].count;
      log.extra[1][i] = tel[i].avgSpeedRpmQ16 / 65536.0;
      log.extra[2][i] = tel[i].bandLo;
      log.extra[3][i] = tel[i].bandHi == UINT32_MAX ? -1.0 : static_cast<double>(tel[i].bandHi);
      log.extra[4][i] = tel[i].status;
    }
    log.metadata["counted_by"] = "rwtacho flight core (P=" + std::to_string(cfg.pulsesPerRev) +
                                 ", Ts_us=" + std::to_string(cfg.samplePeriodUs) +
                                 ", window=" + std::to_string(cfg.windowSamples) + ")";
  }
  err = io::writeCountLog(outFile.file(), log, *out);
  if (!err.empty()) {
    return ioError(err);
  }
  if (edgeFile) {
    err = edgeFile->commit();
    if (!err.empty()) {
      return ioError(err);
    }
  }
  err = outFile.commit();
  if (!err.empty()) {
    return ioError(err);
  }
  return 0;
}

}  // namespace

}  // namespace rwtacho::cli
