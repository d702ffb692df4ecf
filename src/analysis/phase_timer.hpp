// The diagnosis's phase timing (AnalyzeOptions::timing, on stderr) and progress reports
// (AnalyzeOptions::progress), with an estimate of the time left in a phase.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

#include "rwtacho/analysis/diagnose.hpp"

namespace rwtacho::analysis {

class PhaseTimer {
 public:
  explicit PhaseTimer(const AnalyzeOptions& o) : opt_(o) {}
  /// Seconds since the analysis started.
  double elapsed() const;
  /// A phase `what` ended: its time on stderr when timing is on.
  void mark(const char* what);
  /// A phase begins (or a candidate of it ended, `done` of `total`, the phase started at
  /// phaseStartSec): one progress report, when progress is on. Thread-safe.
  void report(const std::string& phase, const std::string& candidate = "", std::size_t done = 0, std::size_t total = 0,
              double phaseStartSec = 0.0);

 private:
  const AnalyzeOptions& opt_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point t0_ = start_;
  std::mutex lock_;
};

}  // namespace rwtacho::analysis
