// rwtacho analyze: the analysis loop on a count log.
#include <cmath>
#include <cstdio>

#include "analyze_env.hpp"
#include "args.hpp"
#include "commands.hpp"
#include "input_log.hpp"
#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/html_report.hpp"
#include "rwtacho/analysis/log_observations.hpp"
#include "rwtacho/analysis/report.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/io/count_log.hpp"
#include "rwtacho/io/numbers.hpp"

namespace rwtacho::cli {

namespace {

/// Turns a count log into the engine's observations, with the flags' overrides. Returns "" or an
/// error; warnings go to `warn`.
std::string toObservations(const io::CountLog& log, std::optional<std::int64_t> pulses, std::optional<double> ts,
                           bool ignoreRef, analysis::Observations& obs, std::string& warn) {
  int pulsesPerRev = 0;
  if (pulses) {
    if (*pulses < 1 || *pulses > 1024) {
      return "--pulses-per-rev must be 1..1024 (got " + std::to_string(*pulses) + ")";
    }
    if (log.pulsesPerRev && *log.pulsesPerRev != *pulses) {
      warn += "note: --pulses-per-rev " + std::to_string(*pulses) + " overrides the log's " +
              std::to_string(*log.pulsesPerRev) + "\n";
    }
    pulsesPerRev = static_cast<int>(*pulses);
  } else if (log.pulsesPerRev) {
    pulsesPerRev = *log.pulsesPerRev;
  } else {
    return "the log has no '# pulses_per_rev: P' line: give --pulses-per-rev P";
  }
  double tsSec = 0.0;
  if (ts) {
    if (!(*ts > 0.0)) {
      return "--ts must be > 0 seconds (got " + io::formatReal(*ts) + ")";
    }
    if (log.tsSec && std::fabs(*log.tsSec - *ts) > 1e-12 * *ts) {
      warn += "note: --ts " + io::formatReal(*ts) + " overrides the log's " + io::formatReal(*log.tsSec) + "\n";
    }
    tsSec = *ts;
  } else if (log.tsSec) {
    tsSec = *log.tsSec;
  } else {
    return "the log has no '# ts: S' line: give --ts S (seconds)";
  }
  obs = analysis::observationsFromLog(log, pulsesPerRev, tsSec, !ignoreRef);
  // the time step should be Ts; gaps are allowed (lost samples), shorter steps are not
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < obs.t.size(); ++i) {
    const double dt = obs.t[i] - obs.t[i - 1];
    if (dt < 0.5 * obs.tsSec) {
      return "samples " + std::to_string(i) + " and " + std::to_string(i + 1) + " are " + io::formatReal(dt) +
             " s apart, less than Ts = " + io::formatReal(obs.tsSec) + " s: wrong --ts?";
    }
    gaps += dt > 1.5 * obs.tsSec ? 1U : 0U;
  }
  if (gaps > 0) {
    warn += "note: " + std::to_string(gaps) + " gap(s) in time (lost samples): the count across each gap is unknown\n";
  }
  return "";
}

}  // namespace

int cmdAnalyze(int argc, char** argv) {
  std::optional<std::string> logPath, json, plots, report;
  std::optional<std::int64_t> pulses, maxSteps;
  std::optional<double> ts;
  std::vector<std::string> effectTexts;
  bool diagnose = false, quiet = false, noRef = false;
  ArgParser ap("analyze",
               "LOG [--pulses-per-rev P] [--ts S] [--effect NAME[:key=value,...]]... [--diagnose]\n"
               "       [--json FILE] [--plots DIR] [--report FILE.html]\n"
               "       [--format csv|sr|vcd] [--channel C] [--edges E] [--boundary-phase S] [--columns MAP]",
               "Compares the pulse count model (Son 2021) with a count log, shows where it fails, and with\n"
               "--diagnose tries every effect of the library, names the one that explains the failure, adds\n"
               "it and repeats, showing the error before and after each step.\n"
               "Error metric: the mean negative log-likelihood of the logged counts under the model, in nats\n"
               "per sample (0: every count predicted with certainty); candidates are ranked by BIC.");
  ap.positional("LOG",
                "count log in the CSV contract (# pulses_per_rev, # ts, t,count[,ref_rpm]), a telemetry export "
                "(--columns), or a logic-analyzer capture (.sr sigrok session, .vcd) counted per --ts",
                logPath);
  ap.integer("--pulses-per-rev", "P", "pulses per revolution (overrides or supplies the log's header)", pulses);
  ap.real("--ts", "S", "sampling period, seconds (overrides or supplies the log's header)", ts);
  ap.repeated("--effect", "NAME[:key=value,...]", "add an effect to the model; parameters not given are fitted",
              effectTexts);
  ap.flag("--diagnose", "try every candidate effect and name the missing one (repeats up to --max-steps)", diagnose);
  ap.integer("--max-steps", "N", "diagnosis steps (effects added one after another), default 3", maxSteps);
  ap.flag("--ignore-ref", "do not use the log's ref_rpm column (fit the speed from the counts)", noRef);
  ap.text("--json", "FILE", "write the results as JSON", json);
  ap.text("--plots", "DIR", "write PNG plots (gnuplot) to DIR", plots);
  ap.flag("--quiet", "no report on the terminal", quiet);
  ap.text("--report", "FILE.html", "write one self-contained HTML page (verdict, comparison, candidates, plots)",
          report);
  InputOptions input;
  addInputOptions(ap, input);
  ap.epilog("effects:\n" + effects::effectsHelp());
  switch (ap.parse(argc, argv, 2)) {
    case ArgParser::Result::Help: std::fputs(ap.message().c_str(), stdout); return 0;
    case ArgParser::Result::Error: return usageError("analyze", ap.message());
    case ArgParser::Result::Ok: break;
  }
  if (!logPath) {
    return usageError("analyze", "missing LOG (a count log CSV; see rwtacho analyze --help)");
  }
  analysis::AnalyzeOptions opt;
  opt.diagnose = diagnose;
  if (maxSteps) {
    if (*maxSteps < 1 || *maxSteps > 10) {
      return usageError("analyze", "--max-steps must be 1..10");
    }
    opt.maxSteps = static_cast<int>(*maxSteps);
  }
  for (const std::string& text : effectTexts) {
    std::string err;
    auto spec = effects::parseEffectSpec(text, err);
    if (!spec) {
      return usageError("analyze", err);
    }
    const effects::Effect* e = nullptr;
    err = effects::resolve(*spec, e);
    if (!err.empty()) {
      return usageError("analyze", err);
    }
    opt.userEffects.push_back(*spec);
  }
  io::CountLog log;
  std::string inputNote;
  std::string err = loadInputLog(*logPath, input, ts, pulses, log, inputNote);
  if (!err.empty()) {
    return usageError("analyze", err);
  }
  if (!quiet) {
    std::fputs(inputNote.c_str(), stderr);
  }
  analysis::Observations obs;
  std::string warn;
  err = toObservations(log, pulses, ts, noRef, obs, warn);
  if (!err.empty()) {
    return usageError("analyze", *logPath + ": " + err);
  }
  if (!warn.empty()) {
    std::fputs(warn.c_str(), stderr);
  }
  err = applyAnalyzeEnvironment(opt);
  if (!err.empty()) {
    return usageError("analyze", err);
  }
  analysis::AnalysisResult res;
  err = analysis::analyze(obs, opt, res);
  endProgress();
  if (!err.empty()) {
    return usageError("analyze", err);
  }
  if (!quiet) {
    std::fputs(analysis::textReport(res, *logPath).c_str(), stdout);
  }
  int rc = 0;
  if (json) {
    err = analysis::writeJson(res, *logPath, *json);
    if (!err.empty()) {
      std::fprintf(stderr, "rwtacho analyze: error: %s\n", err.c_str());
      rc = 1;
    }
  }
  if (plots) {
    std::vector<std::string> written;
    err = analysis::writePlots(res, *plots, written);
    if (!err.empty()) {
      std::fprintf(stderr, "rwtacho analyze: error: %s (the report%s was written)\n", err.c_str(),
                   json ? " and the JSON" : "");
      rc = 1;
    } else if (!quiet) {
      std::printf("plots: %zu PNG files in %s\n", written.size(), plots->c_str());
    }
  }
  if (report) {
    err = analysis::writeHtmlReport(res, *logPath, analysis::trueEffectsFromMetadata(log.metadata), *report);
    if (!err.empty()) {
      std::fprintf(stderr, "rwtacho analyze: error: %s\n", err.c_str());
      rc = 1;
    }
  }
  return rc;
}

}  // namespace rwtacho::cli
