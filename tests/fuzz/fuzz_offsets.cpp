// libFuzzer target: the --offsets list of `rwtacho simulate` (d0,d1,... degrees), through the
// CLI's own request builder and the simulator's planner. The first byte picks P (1..64), the
// rest is the list. A list the CLI accepts must reach the simulator unchanged: the planned pulse
// offsets are exactly the numbers given (same count, same doubles). A list it rejects must get an
// error that names --offsets (or the nonuniformity effect's offsets parameter).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fuzz_check.hpp"
#include "rwtacho/io/numbers.hpp"
#include "rwtacho/sim/simulator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) {
    return 0;
  }
  rwtacho::cli::SimOptions o;
  o.pulsesPerRev = 1 + data[0] % 64;
  o.rpm = 60.0;
  o.samples = 4;
  o.offsets = std::string(reinterpret_cast<const char*>(data + 1), size - 1);
  if (o.offsets.empty()) {
    return 0;  // no --offsets given: not this target's input
  }
  rwtacho::sim::SimRequest req;
  std::string err = rwtacho::cli::buildSimRequest(o, req);
  rwtacho::sim::RunPlan plan;
  if (err.empty()) {
    err = rwtacho::sim::plan(req, plan);
  }
  std::vector<double> given;
  const bool isList = rwtacho::io::parseRealList(o.offsets, ',', given);
  if (!err.empty()) {
    FUZZ_CHECK(err.find("offsets") != std::string::npos, "rejection does not name the offsets: " + err);
    return 0;
  }
  FUZZ_CHECK(isList, "accepted something that is not a list of numbers: '" + o.offsets + "'");
  FUZZ_CHECK(plan.offsetsDeg.size() == given.size(), "the simulator uses a different number of offsets");
  for (std::size_t k = 0; k < given.size(); ++k) {
    FUZZ_CHECK(plan.offsetsDeg[k] == given[k], "offset " + std::to_string(k) + " changed on the way: given " +
                                                   rwtacho::io::formatReal(given[k]) + ", simulated " +
                                                   rwtacho::io::formatReal(plan.offsetsDeg[k]));
  }
  return 0;
}
