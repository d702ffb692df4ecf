// The effects library: every physical effect the simulator can produce and the analysis can
// fit, by name. src/effects/registry.cpp holds one registration line per effect.
#pragma once

#include <string>
#include <vector>

#include "rwtacho/effects/effect.hpp"

namespace rwtacho::effects {

/// All effects, in the order the documentation lists them.
const std::vector<const Effect*>& allEffects();
/// nullptr if no effect has that name.
const Effect* findEffect(const std::string& name);
/// "nonuniformity, acceleration, ..." for error messages.
std::string effectNames();
/// A parsed and validated effect instance. Returns "" or an error naming the problem.
std::string resolve(const EffectSpec& spec, const Effect*& effect);
/// --help text for every effect: name, summary, signature, each parameter with its unit.
std::string effectsHelp();

}  // namespace rwtacho::effects
