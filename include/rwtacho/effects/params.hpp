// Effect parameters: the `NAME:key=value,key=value` syntax shared by `rwtacho simulate --effect`
// and `rwtacho analyze --effect`, with typed, range-checked access and errors that name the
// problem ("missed_pulses: p=1.5 is out of range 0..1").
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::effects {

enum class ParamKind : std::uint8_t { Real, Integer, Text, RealList };

/// One documented parameter of an effect. Units are part of the documentation and of --help.
struct ParamSpec {
  std::string key;
  std::string unit;  ///< e.g. "deg", "s", "rpm/s", "1/s", "ppm", "-" for dimensionless
  std::string doc;
  ParamKind kind = ParamKind::Real;
  double minValue = 0.0;  ///< inclusive range for Real/Integer (and each RealList element)
  double maxValue = 0.0;
  std::string defaultText;  ///< empty: no default (the analysis fits it; the simulator may require it)
};

/// key=value pairs of one effect instance. Access is checked against the effect's ParamSpecs.
class Params {
 public:
  Params() = default;
  explicit Params(std::map<std::string, std::string> values) : values_(std::move(values)) {}

  bool has(const std::string& key) const { return values_.count(key) != 0; }
  bool empty() const { return values_.empty(); }
  const std::map<std::string, std::string>& raw() const { return values_; }
  void set(const std::string& key, const std::string& value) { values_[key] = value; }
  void setReal(const std::string& key, double v);

  /// Typed getters; parse errors were reported by validate(), so these only fall back.
  double real(const std::string& key, double fallback) const;
  std::int64_t integer(const std::string& key, std::int64_t fallback) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  std::vector<double> realList(const std::string& key) const;

 private:
  std::map<std::string, std::string> values_;
};

/// An effect named with its parameters, as written on the command line.
struct EffectSpec {
  std::string name;
  Params params;
};

/// Parses "NAME" or "NAME:key=value,key=value". Lists use ';' between elements
/// ("offsets=0.5;-0.2;0"). On error returns nullopt and sets `error`.
std::optional<EffectSpec> parseEffectSpec(const std::string& text, std::string& error);

using io::formatReal;
using io::parseInteger;
using io::parseReal;
using io::parseRealList;

/// Checks `p` against `specs`: unknown keys, malformed numbers, out-of-range values.
/// Returns "" when valid, else a message naming the effect, key and problem.
std::string validateParams(const std::string& effectName, const std::vector<ParamSpec>& specs, const Params& p);

}  // namespace rwtacho::effects
