// Helpers shared by the simulator suites: building requests the way the CLI does, running them
// through either counting path, and small independent reference computations.
#pragma once

#include <cstdint>
#include <gtest/gtest.h>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace rwtacho::simtest {

inline constexpr double kRpm100Over3 = 100.0 / 3.0;  // the paper's "33.33 rpm": 20 deg per 0.1 s
inline constexpr double kRpm50Over3 = 50.0 / 3.0;    // the paper's "16.66 rpm": 10 deg per 0.1 s

inline sim::SimRequest request(int pulses, double tsSec, double rpm, std::size_t samples, double phaseDeg = 0.0,
                               std::uint64_t seed = 1) {
  sim::SimRequest r;
  r.setup.pulsesPerRev = pulses;
  r.setup.tsSec = tsSec;
  r.setup.rpm = rpm;
  r.setup.samples = samples;
  r.setup.phaseDeg = phaseDeg;
  r.setup.seed = seed;
  return r;
}

/// Adds an effect by name, validated like `--effect NAME:k=v,...` (fails the test on a bad spec).
inline void addEffect(sim::SimRequest& r, const std::string& name, std::map<std::string, std::string> kv = {}) {
  effects::EffectSpec spec{name, effects::Params(std::move(kv))};
  const effects::Effect* e = nullptr;
  const std::string err = effects::resolve(spec, e);
  ASSERT_EQ(err, "") << name;
  r.effects.push_back(sim::EffectInstance{e, spec.params});
}

/// Same, from the CLI text "NAME:key=value,..." (lists with ';').
inline void addEffectText(sim::SimRequest& r, const std::string& text) {
  std::string err;
  auto spec = effects::parseEffectSpec(text, err);
  ASSERT_TRUE(spec.has_value()) << err;
  const effects::Effect* e = nullptr;
  err = effects::resolve(*spec, e);
  ASSERT_EQ(err, "") << text;
  r.effects.push_back(sim::EffectInstance{e, spec->params});
}

/// "a;b;c" for offsets=...
inline std::string joinList(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    s += (s.empty() ? "" : ";") + effects::formatReal(x);
  }
  return s;
}

/// Runs `r` and returns the result; a planning error fails the test.
inline sim::SimResult run(const sim::SimRequest& r) {
  sim::SimResult res;
  const std::string err = sim::simulate(r, res);
  EXPECT_EQ(err, "");
  return res;
}

inline sim::SimResult runEdgePath(sim::SimRequest r) {
  r.forceEdgePath = true;
  sim::SimResult res = run(r);
  EXPECT_FALSE(res.fastPath);
  return res;
}

/// The planning error of `r` ("" if it plans).
inline std::string planError(const sim::SimRequest& r) {
  sim::RunPlan p;
  return sim::plan(r, p);
}

inline std::int64_t sum(const std::vector<std::int64_t>& v) {
  return std::accumulate(v.begin(), v.end(), std::int64_t{0});
}

inline double mean(const std::vector<std::int64_t>& v) {
  return v.empty() ? 0.0 : static_cast<double>(sum(v)) / static_cast<double>(v.size());
}

inline double variance(const std::vector<std::int64_t>& v) {
  const double m = mean(v);
  double s = 0.0;
  for (auto c : v) {
    s += (static_cast<double>(c) - m) * (static_cast<double>(c) - m);
  }
  return v.size() > 1 ? s / static_cast<double>(v.size() - 1) : 0.0;
}

}  // namespace rwtacho::simtest
