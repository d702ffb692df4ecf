// Output of the analysis loop: the terminal report, the JSON file, the plots (gnuplot).
#pragma once

#include <string>

#include "rwtacho/analysis/diagnose.hpp"

namespace rwtacho::analysis {

/// The human report (what a wheel engineer reads on the terminal).
std::string textReport(const AnalysisResult& r, const std::string& logName);

/// The --json file. Returns "" or an error.
std::string writeJson(const AnalysisResult& r, const std::string& logName, const std::string& path);

/// PNG plots in `dir` (created if missing), drawn by gnuplot from data files written beside them.
/// Returns "" or an error (gnuplot missing, directory not writable); `written` lists the PNGs.
std::string writePlots(const AnalysisResult& r, const std::string& dir, std::vector<std::string>& written);

}  // namespace rwtacho::analysis
