// libFuzzer target: the effect specification NAME[:key=value,...] of --effect (both commands).
// A spec it accepts must round-trip: formatted back as NAME:k=v,... and parsed again it is the
// same effect with the same parameters; resolving it against the effect library either works or
// names the effect (unknown effect, unknown parameter, bad value). A spec it rejects must get an
// error that quotes the spec or names the effect.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "rwtacho/effects/params.hpp"
#include "rwtacho/effects/registry.hpp"

namespace {
std::string format(const rwtacho::effects::EffectSpec& s) {
  std::string out = s.name;
  char sep = ':';
  for (const auto& [k, v] : s.params.raw()) {
    out += sep + k + "=" + v;
    sep = ',';
  }
  return out;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string err;
  const auto spec = rwtacho::effects::parseEffectSpec(text, err);
  if (!spec) {
    // "effect 'SPEC-or-NAME': what is wrong"
    FUZZ_CHECK(err.rfind("effect '", 0) == 0 && err.find("': ") != std::string::npos,
               "rejection does not name the effect: " + err);
    return 0;
  }
  FUZZ_CHECK(!spec->name.empty(), "accepted an empty effect name");
  // every ','-separated item of the input is one parameter: none silently dropped
  const auto colon = text.find(':');
  if (colon != std::string::npos) {
    std::size_t items = 1;
    for (std::size_t i = colon + 1; i < text.size(); ++i) {
      items += text[i] == ',' ? 1U : 0U;
    }
    FUZZ_CHECK(items == spec->params.raw().size(), "an item of '" + text + "' was dropped");
  }
  const std::string canonical = format(*spec);
  std::string err2;
  const auto again = rwtacho::effects::parseEffectSpec(canonical, err2);
  FUZZ_CHECK(again.has_value(), "canonical form '" + canonical + "' does not parse: " + err2);
  FUZZ_CHECK(again->name == spec->name, "name changed in the round trip");
  FUZZ_CHECK(again->params.raw() == spec->params.raw(), "parameters changed in the round trip: " + canonical);
  const rwtacho::effects::Effect* e = nullptr;
  const std::string rerr = rwtacho::effects::resolve(*spec, e);
  if (rerr.empty()) {
    FUZZ_CHECK(e != nullptr, "resolved to no effect");
  } else {
    FUZZ_CHECK(rerr.find(spec->name) != std::string::npos, "resolve error does not name the effect: " + rerr);
  }
  return 0;
}
