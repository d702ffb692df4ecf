// Runs one simulation and exits: the subject of check_fast_path_cost.py, which counts its
// instructions under callgrind. Usage: sim_cost_probe RPM SAMPLES [edge]
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fputs("usage: sim_cost_probe RPM SAMPLES [edge]\n", stderr);
    return 2;
  }
  rwtacho::sim::SimRequest r;
  r.setup.pulsesPerRev = 18;
  r.setup.tsSec = 0.1;
  r.setup.rpm = std::atof(argv[1]);
  r.setup.phaseDeg = 3.0;
  r.setup.samples = static_cast<std::size_t>(std::atoll(argv[2]));
  r.forceEdgePath = argc > 3 && std::string(argv[3]) == "edge";
  r.effects.push_back({rwtacho::effects::findEffect("nonuniformity"),
                       rwtacho::effects::Params(std::map<std::string, std::string>{{"theta_e", "1"}})});
  rwtacho::sim::SimResult res;
  const std::string err = rwtacho::sim::simulate(r, res);
  if (!err.empty()) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 1;
  }
  std::printf("fast_path=%d edges=%llu lookups=%llu\n", res.fastPath ? 1 : 0,
              static_cast<unsigned long long>(res.edges), static_cast<unsigned long long>(res.geometryLookups));
  return 0;
}
