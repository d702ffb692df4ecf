// The true parameters of a simulated run (sim_truth.hpp).
#include "sim_truth.hpp"

namespace rwtacho::cli {

analysis::TrueEffects simulationTruth(const sim::SimRequest& req, const sim::SimResult& res) {
  analysis::TrueEffects out;
  for (const sim::EffectInstance& inst : req.effects) {
    out.push_back(analysis::TrueEffect{inst.effect->name(), inst.effect->trueParams(inst.params, res.offsetsDeg)});
  }
  return out;
}

void recordTruth(const analysis::TrueEffects& truth, io::CountLog& log) {
  for (const auto& e : truth) {
    log.metadata[analysis::trueMetadataKey(e.effect)] = analysis::trueMetadataValue(e);
  }
}

}  // namespace rwtacho::cli
