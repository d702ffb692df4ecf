// The true parameters of the effects behind a log, when they are known: a simulated log can
// carry them in its header (`rwtacho simulate --record-truth` writes "# true_EFFECT: key=value,
// key=value,..."), the demo knows them. The HTML report shows them beside the fitted ones.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rwtacho::analysis {

struct TrueEffect {
  std::string effect;
  std::vector<std::pair<std::string, double>> params;  ///< numeric parameters only, in order
};
using TrueEffects = std::vector<TrueEffect>;

/// The metadata key of an effect's truth line: "true_" + effect.
std::string trueMetadataKey(const std::string& effect);
/// "key=value,key=value" (values with %.10g).
std::string trueMetadataValue(const TrueEffect& e);
/// Every "true_EFFECT" entry of a count log's metadata; malformed items are skipped.
TrueEffects trueEffectsFromMetadata(const std::map<std::string, std::string>& metadata);
/// The true value of effect.key, or nullptr.
const double* findTrue(const TrueEffects& t, const std::string& effect, const std::string& key);

}  // namespace rwtacho::analysis
