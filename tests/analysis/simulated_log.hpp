// A count log from the simulator for the analysis tests: P, Ts, speed, samples, effect specs,
// with or without its ref_rpm column, from a seed.
#pragma once

#include <cstdint>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace rwtacho::analysis::testing {

inline Observations simulatedLog(int p, double ts, double rpm, std::size_t n,
                                 const std::vector<std::string>& effectSpecs, bool ref, std::uint64_t seed = 2) {
  sim::SimRequest req;
  req.setup.pulsesPerRev = p;
  req.setup.tsSec = ts;
  req.setup.rpm = rpm;
  req.setup.samples = n;
  req.setup.seed = seed;
  req.setup.phaseDeg = 5.0;
  for (const auto& text : effectSpecs) {
    std::string err;
    auto spec = effects::parseEffectSpec(text, err);
    const effects::Effect* e = nullptr;
    EXPECT_EQ(effects::resolve(*spec, e), "");
    req.effects.push_back(sim::EffectInstance{e, spec->params});
  }
  sim::SimResult r;
  EXPECT_EQ(sim::simulate(req, r), "");
  Observations o;
  o.pulsesPerRev = p;
  o.tsSec = ts;
  o.t = r.tNominal;
  o.counts = r.counts;
  if (ref) {
    o.refRpm = r.refRpm;
  }
  return o;
}

}  // namespace rwtacho::analysis::testing
