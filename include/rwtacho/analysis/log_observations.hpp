// The parsed count log (io::CountLog) as the analysis' observations: the one conversion the CLI,
// the tests and the benchmarks share.
#pragma once

#include <string>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/io/count_log.hpp"

namespace rwtacho::analysis {

/// The log's samples (t, counts and, when `withRef` and the log has a ref_rpm column, the
/// reference speeds) with the pulses per revolution and the sampling period the caller chose (the
/// log's header or its own override). Nothing is checked: the times are carried as they are.
Observations observationsFromLog(const io::CountLog& log, int pulsesPerRev, double tsSec, bool withRef = true);

/// The same with P and Ts from the log's header, the reference speeds included. Returns "" or
/// what the header lacks ("the log has no '# pulses_per_rev: P' line", or the same of '# ts: S');
/// `out` is then empty.
std::string observationsFromLog(const io::CountLog& log, Observations& out);

}  // namespace rwtacho::analysis
