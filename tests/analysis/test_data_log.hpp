// A count log of tests/data read into the analysis' observations (the analysis tests' one reader).
#pragma once

#include <gtest/gtest.h>
#include <string>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/io/count_log.hpp"

namespace rwtacho::analysis::testing {

/// tests/data/`name` as observations; a failure of the test when it cannot be read or names no
/// pulses_per_rev or ts (the observations are then empty).
inline Observations readDataLog(const std::string& name) {
  Observations o;
  io::CountLog log;
  EXPECT_EQ(io::readCountLog(std::string(RWTACHO_TEST_DATA_DIR) + "/" + name, log), "");
  if (!log.pulsesPerRev || !log.tsSec) {
    ADD_FAILURE() << name << " names no pulses_per_rev or ts";
    return o;
  }
  o.pulsesPerRev = *log.pulsesPerRev;
  o.tsSec = *log.tsSec;
  o.t = log.t;
  o.counts = log.count;
  o.refRpm = log.refRpm;
  return o;
}

}  // namespace rwtacho::analysis::testing
