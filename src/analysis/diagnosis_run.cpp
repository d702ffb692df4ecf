#include "diagnosis_run.hpp"

#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/registry.hpp"

namespace rwtacho::analysis {

std::string modelName(const std::vector<std::string>& v) {
  if (v.empty()) {
    return "paper";
  }
  std::string s = "paper";
  for (const auto& x : v) {
    s += " + " + x;
  }
  return s;
}

std::vector<std::string> termNames(const Engine& e) {
  std::vector<std::string> v;
  for (const auto& t : e.terms()) {
    v.push_back(t->effect().name());
  }
  return v;
}

std::size_t registryIndex(const std::string& name) {
  const auto& all = effects::allEffects();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i]->name() == name) {
      return i;
    }
  }
  return all.size();
}

void markWarm(const Engine& e) {
  for (const auto& t : e.terms()) {
    t->setWarm(e.observations().size());
  }
}

std::string stepName(int stepNo) { return "step " + std::to_string(stepNo + 1); }

}  // namespace rwtacho::analysis
