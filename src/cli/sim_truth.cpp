#include "sim_truth.hpp"

#include <cmath>

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::cli {

analysis::TrueEffects simulationTruth(const sim::SimRequest& req, const sim::SimResult& res) {
  analysis::TrueEffects out;
  for (const sim::EffectInstance& inst : req.effects) {
    analysis::TrueEffect e;
    e.effect = inst.effect->name();
    if (e.effect == "nonuniformity" && !res.offsetsDeg.empty()) {
      double mean = 0.0;
      for (double d : res.offsetsDeg) {
        mean += d / static_cast<double>(res.offsetsDeg.size());
      }
      double thetaE = 0.0;
      for (double d : res.offsetsDeg) {
        thetaE = std::max(thetaE, std::fabs(d - mean));
      }
      e.params.emplace_back("theta_e", thetaE);
      for (std::size_t k = 0; k < res.offsetsDeg.size(); ++k) {
        e.params.emplace_back("d" + std::to_string(k), res.offsetsDeg[k] - mean);
      }
    } else {
      for (const auto& [k, v] : inst.params.raw()) {
        double x = 0.0;
        if (io::parseReal(v, x)) {
          e.params.emplace_back(k, x);
        }
      }
    }
    out.push_back(e);
  }
  return out;
}

void recordTruth(const analysis::TrueEffects& truth, io::CountLog& log) {
  for (const auto& e : truth) {
    log.metadata[analysis::trueMetadataKey(e.effect)] = analysis::trueMetadataValue(e);
  }
}

}  // namespace rwtacho::cli
