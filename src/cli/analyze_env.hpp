// rwtacho analyze's run-time settings from the environment and the terminal: RWTACHO_THREADS,
// RWTACHO_TIMING, and a progress line on stderr when stderr is a terminal.
#pragma once

#include <string>

#include "rwtacho/analysis/diagnose.hpp"

namespace rwtacho::cli {

/// Reads RWTACHO_THREADS (a whole number >= 1; unset: all cores) and RWTACHO_TIMING (set to
/// anything but "" or "0": phase timing on stderr) into opt, and installs a progress line on
/// stderr if stderr is a terminal. Returns "" or an error naming the bad variable.
std::string applyAnalyzeEnvironment(analysis::AnalyzeOptions& opt);

/// Parses RWTACHO_THREADS' value: "" (unset) gives 0 (all cores). Returns "" or an error.
std::string parseThreads(const char* text, unsigned& threads);

/// The progress line for one report (without the carriage return), e.g.
/// "rwtacho analyze: step 1: candidates 3/10 (clock_drift), 12 s, about 28 s left in this phase".
std::string progressLine(const analysis::Progress& p);

/// Clears the progress line if one was drawn (before the report is printed).
void endProgress();

}  // namespace rwtacho::cli
