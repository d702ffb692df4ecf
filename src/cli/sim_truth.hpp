// The true parameters of a simulated run, for the HTML report's "true beside fitted": what each
// effect says they were (effects::Effect::trueParams: its numeric parameters as given, or what
// the run drew, such as the pulse offsets).
#pragma once

#include "rwtacho/analysis/true_params.hpp"
#include "rwtacho/io/count_log.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace rwtacho::cli {

analysis::TrueEffects simulationTruth(const sim::SimRequest& req, const sim::SimResult& res);
/// Adds the truth to a log's header as "# true_EFFECT: key=value,..." lines.
void recordTruth(const analysis::TrueEffects& truth, io::CountLog& log);

}  // namespace rwtacho::cli
