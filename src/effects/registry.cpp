// The effects library. To add an effect: write src/effects/<name>.cpp defining
// `const Effect& <camelName>Effect()` (the build globs src/effects/*.cpp) and add one
// line to RWTACHO_EFFECTS below. The order here is the order of --help and of diagnosis ties.
#include "rwtacho/effects/registry.hpp"

#include <sstream>

#include "rwtacho/effects/model_term.hpp"

#define RWTACHO_EFFECTS(X) \
  X(nonuniformity)         \
  X(acceleration)          \
  X(speedRipple)           \
  X(samplingJitter)        \
  X(clockDrift)            \
  X(missedPulses)          \
  X(spuriousPulses)        \
  X(edgeJitter)            \
  X(debounce)              \
  X(freezingLatch)         \
  X(counterWidth)

namespace rwtacho::effects {

#define RWTACHO_DECLARE(fn) const Effect& fn##Effect();
RWTACHO_EFFECTS(RWTACHO_DECLARE)
#undef RWTACHO_DECLARE

std::string Effect::checkForSimulation(const Params&, const SimSetup&) const { return ""; }
std::unique_ptr<ModelTerm> Effect::makeTerm() const { return nullptr; }
std::vector<std::pair<std::string, double>> Effect::trueParams(const Params& p,
                                                               const std::vector<double>& /*offsetsDeg*/) const {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [k, v] : p.raw()) {
    double x = 0.0;
    if (parseReal(v, x)) {
      out.emplace_back(k, x);
    }
  }
  return out;
}

const std::vector<const Effect*>& allEffects() {
#define RWTACHO_ADDRESS(fn) &fn##Effect(),
  static const std::vector<const Effect*> all{RWTACHO_EFFECTS(RWTACHO_ADDRESS)};
#undef RWTACHO_ADDRESS
  return all;
}

const Effect* findEffect(const std::string& name) {
  for (const Effect* e : allEffects()) {
    if (e->name() == name) {
      return e;
    }
  }
  return nullptr;
}

std::string effectNames() {
  std::string s;
  for (const Effect* e : allEffects()) {
    s += (s.empty() ? "" : ", ") + e->name();
  }
  return s;
}

std::string resolve(const EffectSpec& spec, const Effect*& effect) {
  effect = findEffect(spec.name);
  if (effect == nullptr) {
    return "unknown effect '" + spec.name + "' (known: " + effectNames() + ")";
  }
  return validateParams(spec.name, effect->params(), spec.params);
}

std::string effectsHelp() {
  std::ostringstream o;
  for (const Effect* e : allEffects()) {
    o << "  " << e->name() << "\n      " << e->summary() << "\n      looks like: " << e->signature() << "\n";
    for (const ParamSpec& p : e->params()) {
      o << "      " << p.key << " [" << p.unit << "]";
      if (p.kind == ParamKind::Real || p.kind == ParamKind::Integer || p.kind == ParamKind::RealList) {
        o << " (" << formatReal(p.minValue) << ".." << formatReal(p.maxValue) << ")";
      }
      if (!p.defaultText.empty()) {
        o << " default " << p.defaultText;
      }
      o << ": " << p.doc << "\n";
    }
  }
  return o.str();
}

}  // namespace rwtacho::effects
