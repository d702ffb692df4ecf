// The rwtacho subcommands.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/core/telemetry.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace rwtacho::cli {

/// The simulate flags, after parsing (also used by the demo).
struct SimOptions {
  std::int64_t pulsesPerRev = 18;
  double tsSec = 0.1;
  double rpm = 0.0;
  std::size_t samples = 0;
  double phaseDeg = 0.0;
  std::uint64_t seed = 1;
  std::optional<double> thetaE;
  std::string offsets;
  std::optional<std::string> profile;
  std::vector<std::string> effects;
  std::int64_t window = 18;
  double monitorThetaE = 1.0;
};

std::string buildSimRequest(const SimOptions& o, sim::SimRequest& req);
/// Runs the flight core against the simulated bench; one telemetry record per sample.
std::string runFlightCore(const sim::SimRequest& req, const SimOptions& o, std::vector<core::TachoTelemetry>& tel,
                          core::TachoConfig& cfgOut);

int cmdSimulate(int argc, char** argv);
int cmdAnalyze(int argc, char** argv);
int cmdDemo(int argc, char** argv);
int cmdWheel(int argc, char** argv);  // CAN nodes (cmd_wheel/fsw/record.cpp)
int cmdFsw(int argc, char** argv);
int cmdRecord(int argc, char** argv);

}  // namespace rwtacho::cli
