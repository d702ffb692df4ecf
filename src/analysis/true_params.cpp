#include "rwtacho/analysis/true_params.hpp"

#include <cstdio>

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::analysis {

namespace {
const std::string kPrefix = "true_";
}

std::string trueMetadataKey(const std::string& effect) { return kPrefix + effect; }

std::string trueMetadataValue(const TrueEffect& e) {
  std::string s;
  for (const auto& [k, v] : e.params) {
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", v);
    s += (s.empty() ? "" : ",") + k + "=" + b;
  }
  return s;
}

TrueEffects trueEffectsFromMetadata(const std::map<std::string, std::string>& metadata) {
  TrueEffects out;
  for (const auto& [key, value] : metadata) {
    if (key.compare(0, kPrefix.size(), kPrefix) != 0 || key.size() == kPrefix.size()) {
      continue;
    }
    TrueEffect e;
    e.effect = key.substr(kPrefix.size());
    std::size_t start = 0;
    while (start <= value.size()) {
      const auto comma = value.find(',', start);
      const std::string item = value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto eq = item.find('=');
      double v = 0.0;
      if (eq != std::string::npos && io::parseReal(item.substr(eq + 1), v)) {
        e.params.emplace_back(io::trim(item.substr(0, eq)), v);
      }
      if (comma == std::string::npos) {
        break;
      }
      start = comma + 1;
    }
    out.push_back(e);
  }
  return out;
}

const double* findTrue(const TrueEffects& t, const std::string& effect, const std::string& key) {
  for (const auto& e : t) {
    if (e.effect != effect) {
      continue;
    }
    for (const auto& [k, v] : e.params) {
      if (k == key) {
        return &v;
      }
    }
  }
  return nullptr;
}

}  // namespace rwtacho::analysis
