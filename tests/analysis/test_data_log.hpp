// A count log of tests/data read into the analysis' observations (the analysis tests' one reader).
#pragma once

#include <gtest/gtest.h>
#include <string>

#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/analysis/log_observations.hpp"
#include "rwtacho/io/count_log.hpp"

namespace rwtacho::analysis::testing {

/// tests/data/`name` as observations; a failure of the test when it cannot be read or names no
/// pulses_per_rev or ts (the observations are then empty).
inline Observations readDataLog(const std::string& name) {
  Observations o;
  io::CountLog log;
  EXPECT_EQ(io::readCountLog(std::string(RWTACHO_TEST_DATA_DIR) + "/" + name, log), "");
  const std::string err = observationsFromLog(log, o);
  if (!err.empty()) {
    ADD_FAILURE() << name << ": " << err;
  }
  return o;
}

}  // namespace rwtacho::analysis::testing
