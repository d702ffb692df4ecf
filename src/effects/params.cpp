#include "rwtacho/effects/params.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::effects {

using io::formatReal;
using io::parseInteger;
using io::parseReal;
using io::parseRealList;
using io::trim;

void Params::setReal(const std::string& key, double v) { values_[key] = formatReal(v); }

double Params::real(const std::string& key, double fallback) const {
  const auto it = values_.find(key);
  double v = 0.0;
  return (it != values_.end() && parseReal(it->second, v)) ? v : fallback;
}

std::int64_t Params::integer(const std::string& key, std::int64_t fallback) const {
  const auto it = values_.find(key);
  std::int64_t v = 0;
  return (it != values_.end() && parseInteger(it->second, v)) ? v : fallback;
}

std::string Params::text(const std::string& key, const std::string& fallback) const {
  const auto it = values_.find(key);
  return it != values_.end() ? it->second : fallback;
}

std::vector<double> Params::realList(const std::string& key) const {
  std::vector<double> v;
  const auto it = values_.find(key);
  if (it != values_.end()) {
    (void)parseRealList(it->second, ';', v);
  }
  return v;
}

std::optional<EffectSpec> parseEffectSpec(const std::string& text, std::string& error) {
  EffectSpec spec;
  const auto colon = text.find(':');
  spec.name = trim(text.substr(0, colon));
  if (spec.name.empty()) {
    error = "effect '" + text + "': missing effect name (expected NAME[:key=value,...])";
    return std::nullopt;
  }
  for (char c : spec.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      error = "effect '" + text + "': invalid character '" + std::string(1, c) + "' in effect name";
      return std::nullopt;
    }
  }
  if (colon == std::string::npos) {
    return spec;
  }
  std::map<std::string, std::string> kv;
  std::string item;
  std::istringstream in(text.substr(colon + 1));
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    const std::string key = trim(item.substr(0, eq));
    if (eq == std::string::npos || key.empty()) {
      error = "effect '" + spec.name + "': expected key=value, got '" + item + "'";
      return std::nullopt;
    }
    if (kv.count(key) != 0) {
      error = "effect '" + spec.name + "': parameter '" + key + "' given twice";
      return std::nullopt;
    }
    kv[key] = trim(item.substr(eq + 1));
  }
  if (kv.empty()) {
    error = "effect '" + spec.name + "': ':' but no parameters";
    return std::nullopt;
  }
  // getline drops a last empty item: "k=1," would pass while "k=1,,j=2" fails
  if (text.back() == ',') {
    error = "effect '" + spec.name + "': expected key=value after the last ',' (a trailing comma)";
    return std::nullopt;
  }
  spec.params = Params(std::move(kv));
  return spec;
}

std::string validateParams(const std::string& effectName, const std::vector<ParamSpec>& specs, const Params& p) {
  for (const auto& [key, value] : p.raw()) {
    const ParamSpec* spec = nullptr;
    for (const auto& s : specs) {
      if (s.key == key) {
        spec = &s;
      }
    }
    if (spec == nullptr) {
      std::string known;
      for (const auto& s : specs) {
        known += (known.empty() ? "" : ", ") + s.key;
      }
      return effectName + ": unknown parameter '" + key + "' (known: " + (known.empty() ? "none" : known) + ")";
    }
    auto rangeText = [&] { return formatReal(spec->minValue) + ".." + formatReal(spec->maxValue); };
    switch (spec->kind) {
      case ParamKind::Real: {
        double v = 0.0;
        if (!parseReal(value, v)) {
          return effectName + ": " + key + "='" + value + "' is not a number";
        }
        if (v < spec->minValue || v > spec->maxValue) {
          return effectName + ": " + key + "=" + value + " is out of range " + rangeText() + " " + spec->unit;
        }
        break;
      }
      case ParamKind::Integer: {
        std::int64_t v = 0;
        if (!parseInteger(value, v)) {
          return effectName + ": " + key + "='" + value + "' is not an integer";
        }
        if (static_cast<double>(v) < spec->minValue || static_cast<double>(v) > spec->maxValue) {
          return effectName + ": " + key + "=" + value + " is out of range " + rangeText();
        }
        break;
      }
      case ParamKind::RealList: {
        std::vector<double> v;
        if (!parseRealList(value, ';', v)) {
          return effectName + ": " + key + "='" + value + "' is not a ';'-separated list of numbers";
        }
        for (double x : v) {
          if (x < spec->minValue || x > spec->maxValue) {
            return effectName + ": " + key + " element " + formatReal(x) + " is out of range " + rangeText() + " " +
                   spec->unit;
          }
        }
        break;
      }
      case ParamKind::Text:
        if (value.empty()) {
          return effectName + ": " + key + " is empty";
        }
        break;
    }
  }
  return "";
}

}  // namespace rwtacho::effects
