// The true parameters of a simulated run, for the HTML report's "true beside fitted": each
// effect's numeric parameters as given, and for nonuniformity the offsets actually drawn
// (d0 .. d(P-1), mean removed, and theta_e = their largest magnitude, as the fit defines it).
#pragma once

#include "rwtacho/analysis/true_params.hpp"
#include "rwtacho/io/count_log.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace rwtacho::cli {

analysis::TrueEffects simulationTruth(const sim::SimRequest& req, const sim::SimResult& res);
/// Adds the truth to a log's header as "# true_EFFECT: key=value,..." lines.
void recordTruth(const analysis::TrueEffects& truth, io::CountLog& log);

}  // namespace rwtacho::cli
